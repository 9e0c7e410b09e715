"""Headless Chromium for page tests: found on the machine, or installed with apt when missing."""

from __future__ import annotations

import os
import shutil
import subprocess

import pytest

#: Flags for a quiet headless start on a machine with a closed network.
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync"]


def chromium_path() -> str:
    """Return the path of a Chromium binary, installing Debian's ``chromium`` if needed.

    Skips the calling test, with the reason, when Chromium is absent and cannot be installed
    (not root, no apt-get, or the install fails).
    """
    for name in ("chromium", "chromium-browser"):
        found = shutil.which(name)
        if found:
            return found
    if shutil.which("apt-get") is None or os.geteuid() != 0:
        pytest.skip("chromium is not installed and cannot be installed here (needs root apt-get)")
    env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
    for command in (["apt-get", "update", "-qq"], ["apt-get", "install", "-y", "-qq", "chromium"]):
        done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=900)
        if done.returncode != 0:
            pytest.skip(f"chromium could not be installed: {' '.join(command)} failed: "
                        f"{done.stderr.strip()[-300:]}")
    found = shutil.which("chromium")
    if found is None:
        pytest.skip("apt-get installed chromium but no chromium binary is on PATH")
    return found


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
