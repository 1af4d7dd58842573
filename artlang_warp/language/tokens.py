"""Tokenisation: spans in the command, normalised words, word classes, typo correction.

Normalisation is per token so that every token keeps its span in the command: lower case, curly
apostrophes straightened, accents and compatibility forms folded ("Ｏｐｅｎ" → "open", "électrique"
→ "electrique"), degree and inch signs unified. Words not in the lexicon are tried as plurals of
known nouns, then corrected within one edit; what is left is an open-vocabulary word (tag 0).
"""

from __future__ import annotations

import re
import unicodedata

from . import lexicon as lx
from .typos import correct

__all__ = ["Tokens", "tokenize"]

_PI = r"(?:\d+(?:\.\d+)?\s*\*?\s*)?(?:pi|π)(?![^\W\d_])(?:\s*/\s*\d+)?"
"""A multiple of π as written: "pi/4", "2pi", "3 pi/4", "3*π/2"."""
_TOKEN_RE = re.compile(
    r"""
      \d+(?:st|nd|rd|th)(?![^\W\d_])                        # 1st 2nd 3rd 4th
    | """ + _PI + r"""                                          # pi/4, 2pi, 3 pi/4, π/2
    | (?:(?<![^\s(])-)?(?:\d+(?:\.\d+)?|\.\d+)(?:/\d+)?     # 30, 2.5, .5, -20, 1/3
    | [½¼¾⅓⅔⅕⅖⅗⅘⅙⅚⅛⅜⅝⅞]
    | ['’‘`´](?:s|t|d|ll|re|ve|m)(?![^\W\d_])                # 's 't 'd ...
    | [^\W\d_]+(?:_[^\W_]+)+                                # link_1, left_door_joint: a name
    | [^\W\d_]+
    | [%°º″"\#,;.!?:&+]
    """,
    re.VERBOSE | re.IGNORECASE,
)
_ORD_DIGITS_RE = re.compile(r"\d+(?:st|nd|rd|th)$")
_PI_RE = re.compile(_PI)
_FRACTION_CHARS = frozenset("½¼¾⅓⅔⅕⅖⅗⅘⅙⅚⅛⅜⅝⅞")
_SYMBOLS = {"º": "°", "″": '"', "’": "'", "‘": "'", "`": "'", "´": "'"}

_WORD_CACHE: dict[str, tuple[str, int, bool]] = {}
_WORD_CACHE_MAX = 16384


class Tokens:
    """Parallel lists over the tokens of one command."""

    __slots__ = ("text", "words", "tags", "starts", "ends", "typos")

    def __init__(self, text: str) -> None:
        self.text = text
        """The (NFC-normalised) command the spans index into."""
        self.words: list[str] = []
        """Normalised, typo-corrected words."""
        self.tags: list[int] = []
        """Word-class bits (``lexicon.VERB | ...``); 0 for an open-vocabulary word."""
        self.starts: list[int] = []
        self.ends: list[int] = []
        self.typos: list[bool] = []
        """Whether the word was corrected by edit distance 1."""


def _fold(tok: str) -> str:
    """Fold case, accents and compatibility forms of a non-ASCII token."""
    t = tok.casefold()
    for a, b in _SYMBOLS.items():
        t = t.replace(a, b)
    if t.isascii():
        return t
    t = unicodedata.normalize("NFKD", t)
    return "".join(c for c in t if not unicodedata.combining(c))


_ALIASES = {"ur": "your", "yr": "your"}
"""Chat spellings read as the word they stand for ("the door on ur left")."""
_NUMBER_ABBREVIATIONS = frozenset({"no", "nr", "num", "nb"})
"""Abbreviations of "number" written with a full stop ("drawer no. 4"): the stop is not a sentence end."""


def _classify(raw: str) -> tuple[str, int, bool]:
    """(word, tags, corrected) for one raw token; memoised, the vocabulary of commands is small."""
    hit = _WORD_CACHE.get(raw)
    if hit is not None:
        return hit
    ascii_ = raw.isascii()
    if raw in _FRACTION_CHARS:
        out = (raw, lx.DIGIT, False)
        _WORD_CACHE[raw] = out
        return out
    word = raw.lower() if ascii_ else _fold(raw)
    word = _ALIASES.get(word, word)
    tags = lx.TAGS.get(word, 0)
    typo = False
    c = word[0]
    if _PI_RE.fullmatch(raw.lower()):  # "pi/4" → "pi/4", "3 * π/4" → "3pi/4": an angle in radians
        word, tags = re.sub(r"[\s*]", "", raw.lower()).replace("π", "pi"), lx.DIGIT
    elif c.isdigit() or c in "-." and len(word) > 1:
        tags = lx.ORD if _ORD_DIGITS_RE.match(word) else lx.DIGIT
    elif tags == 0 and word.isalpha():
        sing, plural = lx.singular(word)
        if plural and sing in lx.TAGS:
            tags = lx.TAGS[sing] & lx.NOUN or lx.NOUN
        elif ascii_:  # a word written with accents or another script is foreign, not a typo
            fixed = correct(word)
            if fixed is not None:
                word, tags, typo = fixed, lx.TAGS.get(fixed, 0), True
    out = (word, tags, typo)
    if len(_WORD_CACHE) < _WORD_CACHE_MAX:
        _WORD_CACHE[raw] = out
    return out


def tokenize(command: str) -> Tokens:
    """Split a command into classified tokens (see the module docstring)."""
    text = command if command.isascii() else unicodedata.normalize("NFC", command)
    toks = Tokens(text)
    words, tags, starts, ends, typos = toks.words, toks.tags, toks.starts, toks.ends, toks.typos
    for m in _TOKEN_RE.finditer(text):
        word, tag, typo = _classify(m.group())
        words.append(word)
        tags.append(tag)
        starts.append(m.start())
        ends.append(m.end())
        typos.append(typo)
    for k in range(len(words) - 2, 0, -1):  # "drawer no. 4": the number's abbreviation keeps its digits
        if words[k] == "." and words[k - 1] in _NUMBER_ABBREVIATIONS and tags[k + 1] & lx.DIGIT:
            for column in (words, tags, starts, ends, typos):
                del column[k]
    for k in range(1, len(words) - 1):  # "drawer no 4" is "drawer number 4", not a "no"
        if words[k] in _NUMBER_ABBREVIATIONS and tags[k - 1] & lx.NOUN and tags[k + 1] & lx.DIGIT:
            words[k], tags[k] = "number", lx.TAGS.get("number", 0)
    return toks
