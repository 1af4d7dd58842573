"""Questions that pick one part by a superlative: "which drawer is the biggest?", "which is the widest
door?", "which one is the smallest?". The question is the phrase it asks for ("the biggest drawer"),
asked of the one part that phrase names and answered with that part's name (``Directive.complement``
"which"); nothing moves."""

from __future__ import annotations

from . import lexicon as lx

__all__ = ["WHICH", "which_phrase"]

WHICH = "which"
"""The complement of a "which … is the …est" question."""

_COPULAS = ("is", "'s")
_ENDS = frozenset({"?", ".", "!"})
_PLACES = frozenset({"leftmost", "rightmost", "topmost", "uppermost", "lowest", "highest", "bottommost"})


def _superlative(word: str) -> bool:
    """A size word's superlative ("biggest", "widest") or a superlative of place ("leftmost")."""
    return word in _PLACES or (word.endswith("est") and word in lx.ATTRIBUTES)


def which_phrase(words: list[str]) -> str | None:
    """The phrase a "which" question with a superlative asks for: "the biggest drawer" for "which drawer
    is the biggest?" and "which is the biggest drawer?", "the smallest one" for "which one is the
    smallest?"; None for any other command."""
    w = [x for x in words if x not in _ENDS]
    if len(w) < 3 or w[0] != WHICH:
        return None
    if w[1] in _COPULAS:  # "which is the biggest drawer"
        rest, noun = w[2:], []
    else:  # "which drawer is the biggest", "which of the doors is the widest"
        c = next((k for k in range(2, min(len(w), 6)) if w[k] in _COPULAS), None)
        if c is None:
            return None
        noun = [x for x in w[1:c] if x not in ("of", "the", "these", "those")]
        rest = w[c + 1:]
    if rest[:1] == ["the"]:
        rest = rest[1:]
    if not rest or not _superlative(rest[0]) or len(rest) > 3 or not all(x.isalpha() for x in rest):
        return None
    head = rest[1:] or [lx.singular(x)[0] for x in noun] or ["one"]
    return " ".join(["the", rest[0], *head])
