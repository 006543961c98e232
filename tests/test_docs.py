"""The README stays short, and every file the README and the manual link to exists."""

import re
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PAGES = [REPO / "README.md", *sorted((REPO / "docs").glob("*.md"))]


def test_the_readme_has_at_most_200_lines():
    assert len((REPO / "README.md").read_text().splitlines()) <= 200


def test_every_local_link_resolves():
    for page in PAGES:
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", page.read_text()):
            if "://" in target:
                continue
            assert (page.parent / target).exists(), f"{page.name} links to {target}, which is not there"


def test_every_anchor_links_to_a_heading():
    def slugs(page):
        return {re.sub(r"[^a-z0-9 -]", "", h.lower()).strip().replace(" ", "-")
                for h in re.findall(r"^#+ (.*)$", page.read_text(), flags=re.M)}
    for page in PAGES:
        for target, anchor in re.findall(r"\]\(([^)#\s]*)#([^)\s]+)\)", page.read_text()):
            assert anchor in slugs(page.parent / target if target else page), f"{page.name}: #{anchor} in {target}"
