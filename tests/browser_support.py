"""Headless Chromium for page tests: found on the machine (``make browser`` installs it)."""

from __future__ import annotations

import shutil

import pytest

#: Flags for a quiet headless start on a machine with a closed network.
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync"]


def chromium_path() -> str:
    """Return the path of a Chromium binary; skip the calling test, with why, when there is none.

    The test run installs nothing: ``make browser`` (called by ``.ci/run`` before ``make test``)
    installs Debian's ``chromium`` with apt-get where it can.
    """
    for name in ("chromium", "chromium-browser"):
        found = shutil.which(name)
        if found:
            return found
    pytest.skip("no chromium on PATH: the page test needs a headless Chromium; install it with "
                "`make browser` (Debian's chromium through apt-get, as root)")


def open_page(url: str):
    """Load ``url`` in headless Chromium; return (page facts dict, list of errors).

    The facts are the ids of the ``<section>`` elements, the natural widths of the images and
    the page title, read after the load event.
    """
    sync_api = pytest.importorskip("playwright.sync_api")
    executable = chromium_path()
    errors: list[str] = []
    with sync_api.sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=executable, args=CHROMIUM_ARGS)
        try:
            page = browser.new_page()
            page.on("pageerror", lambda error: errors.append(f"page error: {error}"))
            page.on("console", lambda message: errors.append(f"console: {message.text}")
                    if message.type == "error" else None)
            page.goto(url, wait_until="load")
            facts = page.evaluate(
                "() => ({sections: [...document.querySelectorAll('section')].map(s => s.id),"
                " images: [...document.images].map(i => i.complete ? i.naturalWidth : 0),"
                " title: document.title,"
                " headings: [...document.querySelectorAll('h2')].map(h => h.textContent)})")
        finally:
            browser.close()
    return facts, errors
