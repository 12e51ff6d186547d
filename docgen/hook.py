"""MkDocs hook (``hooks:`` in mkdocs.yml): adds the generated pages to the site at build time.

* the references of :data:`docgen.pages.PAGES` (scenario, aircraft, agent config, command line);
* the home page from README.md, the changelog from CHANGELOG.md and the policy cards from policies/README.md,
  their links into ``docs/`` rewritten to site paths, so each text has one copy in git.
"""

from __future__ import annotations

import os
import re
import sys
from pathlib import Path

from mkdocs.structure.files import File, Files

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))  # MkDocs loads a hook by its path: import docgen and this checkout's package

from docgen.pages import PAGES  # noqa: E402

COPIED = {"index.md": "README.md", "changelog.md": "CHANGELOG.md", "policy-cards.md": "policies/README.md"}
"""Site page -> the file of the repository it is made from."""

_LINK = re.compile(r"(\]\()([^)#\s]+)")


def site_link(target: str, source: str) -> str:
    """A link written in the repository file ``source`` (relative to it), as a link from the site's root."""
    if re.match(r"^[a-z]+:", target):
        return target
    path = os.path.normpath(os.path.join(os.path.dirname(source), target))
    for page, origin in COPIED.items():
        if path == origin:
            return page
    return path.removeprefix("docs/")


def copied_page(source: str) -> str:
    """The text of the repository file ``source`` with its relative links rewritten for the site's root."""
    text = (ROOT / source).read_text(encoding="utf-8")
    return _LINK.sub(lambda m: m.group(1) + site_link(m.group(2), source), text)


_ROLE = re.compile(r":(?:mod|class|func|meth|attr|data|exc):<code>(~?)([\w.]+)</code>")


def _reference(match: re.Match) -> str:
    """A Sphinx role of a docstring (``:class:`~a.b.C```, rendered as text) as a cross-reference to the object,
    resolved by mkdocs-autorefs (``optional``: a name outside the API pages stays plain code)."""
    short, target = match.group(1), match.group(2)
    title = target.rsplit(".", 1)[-1] if short else target
    return f'<autoref identifier="{target}" optional><code>{title}</code></autoref>'


def on_page_content(html: str, page, config, files) -> str:
    """Docstrings use Sphinx roles; mkdocstrings renders them as text: turn them into links."""
    return _ROLE.sub(_reference, html)


def on_files(files: Files, config) -> Files:
    """Add every generated and copied page."""
    for path, make in PAGES.items():
        files.append(File.generated(config, path, content=make()))
    for page, source in COPIED.items():
        files.append(File.generated(config, page, content=copied_page(source)))
    return files
