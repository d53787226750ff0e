"""Every relative link in README.md, CHANGELOG.md and docs/*.md resolves: the file or folder it names
exists, and its anchor (``page.md#heading``, or ``#heading`` on the same page) is a heading of that
page, by GitHub's anchor slugs. Links inside code (fenced blocks, inline code) are not links."""
from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = sorted([ROOT / "README.md", ROOT / "CHANGELOG.md", *(ROOT / "docs").glob("*.md")])

FENCE = re.compile(r"^ {0,3}(```|~~~).*?^ {0,3}\1[^\n]*$", re.S | re.M)
INLINE_CODE = re.compile(r"(`+)(?:(?!\1).)+?\1", re.S)
# [text](target) and ![alt](target); the text may hold one level of brackets (an image in a link)
LINK = re.compile(r"!?\[(?:[^\[\]]|\[[^\[\]]*\])*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
HEADING = re.compile(r"^ {0,3}(#{1,6})[ \t]+(.+?)[ \t#]*$", re.M)
EXTERNAL = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")  # http:, https:, mailto:, ...


def strip_code(text: str) -> str:
    return INLINE_CODE.sub("", FENCE.sub("", text))


def slug(heading: str) -> str:
    """GitHub's anchor for a heading: its text as rendered (links, images, code and emphasis
    reduced to their text), lower-cased, punctuation but hyphens and underscores dropped, each
    space a hyphen."""
    text = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link or image: its text
    text = re.sub(r"<[^>]+>", "", text)                         # inline HTML
    text = text.replace("`", "")
    text = re.sub(r"(\*+|(?<!\w)_+|_+(?!\w))", "", text)         # emphasis markers, not snake_case
    text = text.strip().lower()
    text = re.sub(r"[^\w\- ]", "", text)
    return text.replace(" ", "-")


def anchors(page: Path) -> set[str]:
    """Every anchor of a page, the n-th repeat of a slug numbered as GitHub numbers it."""
    seen: dict[str, int] = {}
    out = set()
    for m in HEADING.finditer(FENCE.sub("", page.read_text())):
        s = slug(m.group(2))
        n = seen.get(s, 0)
        out.add(s if n == 0 else f"{s}-{n}")
        seen[s] = n + 1
    return out


def links(page: Path) -> list[str]:
    return [m.group(1) for m in LINK.finditer(strip_code(page.read_text()))]


def test_slugs_are_githubs() -> None:
    assert slug("Which learner to use with demos: RLPD beside SAC+Demo* and the value floor") == \
        "which-learner-to-use-with-demos-rlpd-beside-sacdemo-and-the-value-floor"
    assert slug("Both cures together, at the whole budget (`pick_floor_cured`)") == \
        "both-cures-together-at-the-whole-budget-pick_floor_cured"
    assert slug("Why RLPD starts late: its temperature starts at 1.0 against rewards of 1") == \
        "why-rlpd-starts-late-its-temperature-starts-at-10-against-rewards-of-1"
    assert slug("The grasp: `task=pick`") == "the-grasp-taskpick"
    assert slug("**SAC+Demo\\***") == "sacdemo"


def test_the_checker_finds_a_broken_link(tmp_path: Path) -> None:
    (tmp_path / "a.md").write_text("# A\n\n## Two words\n\n[ok](#two-words) [bad](#three) [file](b.md#x)\n"
                                   "`[code](nowhere.md)`\n\n```\n[fenced](nowhere.md)\n```\n")
    (tmp_path / "b.md").write_text("# X\n")
    assert broken(tmp_path / "a.md") == ["#three"]


def broken(page: Path) -> list[str]:
    bad = []
    for target in links(page):
        if EXTERNAL.match(target):
            continue
        path, _, anchor = target.partition("#")
        dest = (page.parent / path).resolve() if path else page
        if not dest.exists():
            bad.append(target)
        elif anchor and (dest.is_dir() or dest.suffix != ".md" or anchor not in anchors(dest)):
            bad.append(target)
    return bad


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(ROOT)))
def test_every_relative_link_resolves(page: Path) -> None:
    assert broken(page) == [], f"{page.relative_to(ROOT)}: links that do not resolve"
