"""Sub-commands of ``icerisk``; each module exposes ``register(subparsers)``."""
