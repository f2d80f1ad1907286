"""The documentation is self-contained: every relative link of README.md and
docs/*.md, and every *.md file they name in plain text, resolves to a file inside this clone."""
import glob
import os
import re

import pytest

ROOT = os.path.realpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
DOCS = [os.path.join(ROOT, "README.md")] + sorted(glob.glob(os.path.join(ROOT, "docs", "*.md")))

FENCE = re.compile(r"^```.*?^```", re.S | re.M)
INLINE_CODE = re.compile(r"`[^`\n]*`")
INLINE_LINK = re.compile(r"!?\[[^\]\n]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
REFERENCE_LINK = re.compile(r"^\s{0,3}\[[^\]\n]+\]:\s*<?(\S+?)>?(?:\s.*)?$", re.M)
MD_MENTION = re.compile(r"(?<![\w./-])((?:\.\.?/)*[\w./-]*[\w-]\.md)\b")


def relative_targets(text):
    """Link targets outside code, minus absolute URLs (scheme:) and in-page anchors."""
    prose = INLINE_CODE.sub("", FENCE.sub("", text))
    targets = INLINE_LINK.findall(prose) + REFERENCE_LINK.findall(prose)
    return [t for t in targets if not re.match(r"^[a-zA-Z][a-zA-Z0-9+.-]*:", t) and not t.startswith("#")]


def inside_clone(path):
    return os.path.commonpath([ROOT, os.path.realpath(path)]) == ROOT


def resolves(doc, target):
    path = os.path.join(os.path.dirname(doc), target.split("#", 1)[0])
    return inside_clone(path) and os.path.exists(path)


def test_the_docs_are_found():
    assert os.path.join(ROOT, "docs", "formats.md") in DOCS and len(DOCS) > 2


@pytest.mark.parametrize("doc", DOCS, ids=lambda d: os.path.relpath(d, ROOT))
def test_every_relative_link_resolves_inside_the_clone(doc):
    with open(doc, encoding="utf-8") as f:
        broken = [t for t in relative_targets(f.read()) if not resolves(doc, t)]
    assert broken == []


@pytest.mark.parametrize("doc", DOCS, ids=lambda d: os.path.relpath(d, ROOT))
def test_every_markdown_file_named_exists_in_the_clone(doc):
    """Plain mentions such as (docs/sim.md) or `../x/FORMATS.md`, relative to the page or the root."""
    with open(doc, encoding="utf-8") as f:
        mentions = set(MD_MENTION.findall(f.read()))
    missing = [m for m in sorted(mentions)
               if not (resolves(doc, m) or (not m.startswith("..") and resolves(os.path.join(ROOT, "x"), m)))]
    assert missing == []


def test_the_checker_sees_links_and_refuses_ones_leaving_the_clone():
    text = "[a](formats.md) `[b](nowhere.md)` [c](https://example.org) [d](#top) [e](../../x.md#s)\n" \
           "```\n[f](in_code.md)\n```\n[g]: sim.md\n"
    assert relative_targets(text) == ["formats.md", "../../x.md#s", "sim.md"]
    doc = os.path.join(ROOT, "docs", "formats.md")
    assert resolves(doc, "sim.md") and resolves(doc, "../README.md")
    assert not resolves(doc, "../../shared/contract/FORMATS.md")
    assert not resolves(doc, "nowhere.md")
