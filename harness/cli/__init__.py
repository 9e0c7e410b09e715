"""The ``icerisk`` command line: one module per sub-command, shared options in
:mod:`icerisk.cli.options`."""
