"""The parser's closed-class lexicon: verbs, particles, spatial words, relations, amounts, fillers.

Everything here is data built once at import. Head nouns are open-vocabulary: ``NOUNS`` only lists
common part and object nouns so that typo correction never "corrects" them ("oven" is one edit from
"open", "rack" from "back") and so that verb/noun homographs ("the tap", "the switch") read as nouns
after a determiner. Phrase tables map a token tuple to a payload and are keyed by first token, longest
phrase first, so that matching at a position costs one dict lookup and a few tuple compares.
"""

from __future__ import annotations

import itertools

from .graph import Frame, RelationType
from .numbers import CARDINALS, FRACTION_WORDS, NUMBER_WORDS, ORDINALS, PERCENT_WORDS, UNITS

# Word classes, as bits: a word may belong to several ("lower": verb and modifier).
VERB = 1
NOUN = 2
MOD = 4
ATTR = 8
DET = 16
QUANT = 32
PRON = 64
ORD = 128
NUMW = 256
UNIT = 512
CONJ = 1024
FILL = 2048
PART = 4096
PREP = 8192
SEQ = 16384
AMT = 32768
NEG = 65536
MARK = 131072
PUNCT = 262144
DIGIT = 524288

NP_START = DET | QUANT | PRON | ORD | MOD | ATTR | NOUN
"""Classes that can open a referring expression (besides unknown words, which are open-vocabulary nouns)."""
NP_CONT = MOD | ATTR | NOUN | ORD
"""Classes that continue one (besides unknown words)."""


def expand(pattern: str) -> list[tuple[str, ...]]:
    """All token tuples of a pattern: ``a|b`` alternatives, ``[x]`` optional ("to the [far] left")."""
    slots: list[list[str | None]] = []
    for part in pattern.split():
        opt = part.startswith("[") and part.endswith("]")
        alts: list[str | None] = list(part.strip("[]").split("|"))
        if opt:
            alts.append(None)
        slots.append(alts)
    out = []
    for combo in itertools.product(*slots):
        toks = tuple(t for t in combo if t is not None)
        if toks:
            out.append(toks)
    return out


class PhraseTable:
    """Token-tuple → payload, looked up at a position by first token, longest match first.

    Indexed by the first two tokens, so a lookup is two dict probes and a short scan of the phrases
    sharing that prefix.
    """

    __slots__ = ("_index", "_all")

    def __init__(self, entries: list[tuple[str, object]]) -> None:
        self._all: list[tuple[tuple[str, ...], object]] = []
        index: dict[str, tuple[dict[str, list[tuple[tuple[str, ...], int, object]]], list[object]]] = {}
        for pattern, payload in entries:
            for toks in expand(pattern):
                self._all.append((toks, payload))
                seconds, single = index.setdefault(toks[0], ({}, []))
                if len(toks) == 1:
                    if not single:
                        single.append(payload)
                else:
                    seconds.setdefault(toks[1], []).append((toks[2:], len(toks), payload))
        for seconds, _ in index.values():
            for lst in seconds.values():
                lst.sort(key=lambda e: -e[1])
        self._index = index

    def match(self, w: list[str], i: int, n: int) -> tuple[object, int] | None:
        """Longest phrase starting at ``w[i]`` within ``w[:n]``: (payload, index after it), or None."""
        entry = self._index.get(w[i])
        if entry is None:
            return None
        seconds, single = entry
        if i + 1 < n:
            lst = seconds.get(w[i + 1])
            if lst is not None:
                for rest, k, payload in lst:
                    if i + k <= n and (k == 2 or tuple(w[i + 2 : i + k]) == rest):
                        return payload, i + k
        if single:
            return single[0], i + 1
        return None

    def first_words(self) -> set[str]:
        return set(self._index)

    def words(self) -> set[str]:
        return {t for toks, _ in self._all for t in toks}


# --------------------------------------------------------------------------------------------------
# Verbs. Classes: open, close, turn, press (direct); lift/lower (open/close with a default direction);
# push, pull, move, pop, crack, flip (read with their particle); light (leave/get/set...: the action
# comes from a complement such as "open" or an amount).

_VERB_LEMMAS: dict[str, tuple[str, ...]] = {
    "open": ("open", "unfold", "uncover", "unlatch", "unseal", "reopen", "extend", "deploy", "unclose",
             "unshut", "expand", "unzip", "unscrew", "uncap", "unlid"),
    "close": ("close", "shut", "fold", "retract", "latch", "seal", "slam", "reclose", "stow", "tuck",
              "collapse", "cap"),
    "turn": ("turn", "rotate", "twist", "spin", "crank", "wind", "swivel", "pivot", "dial", "revolve",
             "screw"),
    "press": ("press", "depress", "hit", "click", "tap", "toggle", "activate", "trigger", "punch",
              "poke", "actuate", "engage", "squeeze"),
    "push": ("push", "shove"),
    "pull": ("pull", "yank", "tug", "draw", "jerk"),
    "move": ("move", "slide", "shift", "drag", "swing", "nudge", "roll", "bring", "adjust", "position",
             "reposition", "glide", "tilt", "angle", "rock", "guide", "lean", "return", "reset"),
    "lift": ("lift", "raise", "hoist", "elevate"),
    "lower": ("lower", "drop"),
    "pop": ("pop",),
    "crack": ("crack",),
    "flip": ("flip", "flick", "switch"),
    "light": ("leave", "keep", "get", "make", "set", "put", "have", "let", "give", "want", "need",
              "like", "place", "go"),
}  # fmt: skip

_DOUBLING = {"shut", "pop", "tap", "drag", "spin", "flip", "slam", "hit", "set", "put", "get", "let",
             "tug", "cap", "swivel", "dial", "unzip", "jerk"}  # fmt: skip
_NO_DOUBLE = {"swivel", "dial", "jerk"}


def _ing(v: str) -> str:
    if v in _DOUBLING and v not in _NO_DOUBLE:
        return v + v[-1] + "ing"
    if v.endswith("e") and not v.endswith("ee"):
        return v[:-1] + "ing"
    return v + "ing"


VERBS: dict[str, tuple[str, str]] = {}
"""Verb form → (verb class, lemma). Includes gerunds ("opening") for "before/after opening" clauses."""
for _cls, _lemmas in _VERB_LEMMAS.items():
    for _v in _lemmas:
        VERBS[_v] = (_cls, _v)
        VERBS[_ing(_v)] = (_cls, _v)
VERBS["opens"] = ("open", "open")
VERBS["closes"] = ("close", "close")
VERBS["wanna"] = ("light", "want")

LIGHT_VERBS = frozenset(v for v, (c, _) in VERBS.items() if c == "light")

BUTTON_HEADS = frozenset({"button", "switch", "key", "pushbutton", "trigger", "pedal", "plunger",
                          "toggle", "keypad", "buzzer", "bell", "clicker"})  # fmt: skip
"""Heads for which "push"/"flip" means press."""

# --------------------------------------------------------------------------------------------------
# Particles and complements: after the verb ("pull out the drawer") or after the object ("lift the lid
# up", "leave the door open", "turn the stove off").

PARTICLES: dict[str, str] = {
    "open": "open", "opened": "open", "ajar": "ajar", "apart": "open", "unlocked": "open",
    "shut": "close", "closed": "close", "close": "close", "together": "close",
    "up": "up", "upward": "up", "upwards": "up", "down": "down", "downward": "down", "downwards": "down",
    "in": "in", "inward": "in", "inwards": "in", "away": "in", "out": "out", "outward": "out",
    "outwards": "out", "forward": "out", "forwards": "out",
    "left": "left", "leftward": "left", "leftwards": "left", "right": "right", "rightward": "right",
    "rightwards": "right", "clockwise": "right", "cw": "right", "counterclockwise": "left",
    "anticlockwise": "left", "ccw": "left", "widdershins": "left",
    "on": "on", "off": "off", "back": "back", "backward": "back", "backwards": "back",
}  # fmt: skip

DIRECTION_PHRASES = PhraseTable(
    [
        ("counter|anti clockwise", ("left", None)),
        ("toward|towards me|us", ("out", None)),
        ("away from me|us", ("in", None)),
        ("to|toward|towards the left|right [hand] [side]", ("$2", None)),
        ("to|toward|towards my left|right [hand] [side]", ("$2", Frame.USER)),
        ("to|toward|towards your left|right [hand] [side]", ("$2", Frame.CAMERA)),
        ("to|toward|towards its|their left|right [hand] [side]", ("$2", Frame.OBJECT)),
        ("to|toward|towards the top|bottom", ("$2", None)),
        ("to|toward|towards the front|back", ("$2", None)),
    ]
)
"""Direction of motion phrases → (side word, frame). "$2" means: the side word at position 2."""

# --------------------------------------------------------------------------------------------------
# Spatial modifiers, canonicalised (upper → top, centre → middle); the flag marks the extreme forms.

MODIFIERS: dict[str, tuple[str, bool]] = {
    "left": ("left", False), "lefthand": ("left", False), "leftmost": ("left", True),
    "right": ("right", False), "righthand": ("right", False), "rightmost": ("right", True),
    "top": ("top", False), "upper": ("top", False), "uppermost": ("top", True), "topmost": ("top", True),
    "highest": ("top", True), "high": ("top", False), "higher": ("top", False),
    "bottom": ("bottom", False), "lower": ("bottom", False), "lowest": ("bottom", True),
    "bottommost": ("bottom", True), "lowermost": ("bottom", True), "low": ("bottom", False),
    "front": ("front", False), "frontmost": ("front", True), "foremost": ("front", True),
    "fore": ("front", False),
    "back": ("back", False), "rear": ("back", False), "backmost": ("back", True),
    "rearmost": ("back", True), "hindmost": ("back", True), "hind": ("back", False),
    "middle": ("middle", False), "center": ("middle", False), "centre": ("middle", False),
    "central": ("middle", False), "mid": ("middle", False), "centermost": ("middle", True),
    "centremost": ("middle", True), "middlemost": ("middle", True),
    "inner": ("inner", False), "inside": ("inner", False), "interior": ("inner", False),
    "internal": ("inner", False), "innermost": ("inner", True),
    "outer": ("outer", False), "outside": ("outer", False), "exterior": ("outer", False),
    "external": ("outer", False), "outermost": ("outer", True),
}  # fmt: skip

SUPERLATIVE_PREFIX = frozenset({"far", "very", "extreme", "furthest", "farthest", "most", "utmost"})
"""Before a side word they make it extreme: "the far left door", "the very top shelf"."""

MODIFIER_PHRASES = PhraseTable(
    [
        ("left|right|top|upper|bottom|lower|front|back most", ("$0", True)),
    ]
)
"""Hyphenated extremes split by the tokenizer ("left-most")."""

SIDE_WORDS = ("left", "right", "top", "bottom", "front", "back", "middle", "center", "centre", "rear")
_SIDES = "|".join(SIDE_WORDS)

POSITION_PHRASES = PhraseTable(
    [
        (f"on|at|in the [far|very|extreme] {_SIDES} [hand] [side|end|edge|part]", (None,)),
        (f"on|at|in my [far|very] {_SIDES} [hand] [side]", (Frame.USER,)),
        (f"on|at|in your [far|very] {_SIDES} [hand] [side]", (Frame.CAMERA,)),
        (f"on|at|in its|their [far|very] {_SIDES} [hand] [side]", (Frame.OBJECT,)),
        ("on top", (None,)),
        ("up top", (None,)),
        ("in front", (None,)),
        ("in back", (None,)),
        ("in between", (None,)),
        ("furthest|farthest|most to the left|right", (None,)),
    ]
)
"""Positional phrases after a noun ("the door on the left", "the drawer at the top", "on my left").
The side words inside are read back from the tokens; the payload is the frame they set (or None)."""

# --------------------------------------------------------------------------------------------------
# Relations between entities, as prepositional phrases after a noun.

_R = RelationType
RELATION_PHRASES = PhraseTable(
    [
        ("[directly|immediately|just|right] to|on the left [hand] [side] of", _R.LEFT_OF),
        ("[directly|immediately|just] to|on the right [hand] [side] of", _R.RIGHT_OF),
        ("[directly|immediately|just|right] left of", _R.LEFT_OF),
        ("[directly|immediately|just] right of", _R.RIGHT_OF),
        ("to|on my left of", _R.LEFT_OF),
        ("[directly|immediately|just|right] above|over|atop", _R.ABOVE),
        ("[directly|immediately|just|right] on top of", _R.ABOVE),
        ("[directly|immediately|just|right] higher than", _R.ABOVE),
        ("[directly|immediately|just|right] below|under|underneath|beneath|underneath", _R.BELOW),
        ("[directly|immediately|just|right] lower than", _R.BELOW),
        ("[directly|immediately|just|right] next to", _R.NEXT_TO),
        ("[directly|immediately|just|right] beside|besides|alongside|by|near|nearby", _R.NEXT_TO),
        ("[directly|immediately|just|right] adjacent [to]", _R.NEXT_TO),
        ("[right] nearest|closest [to]", _R.NEXT_TO),
        ("[right] close|closer|near|nearer to", _R.NEXT_TO),
        ("by the side of", _R.NEXT_TO),
        ("[directly|immediately|just|right] in front of", _R.IN_FRONT_OF),
        ("[directly|immediately|just|right] behind", _R.BEHIND),
        ("[directly|immediately|just|right] in back of", _R.BEHIND),
        ("[right] [in] between|betwixt", _R.BETWEEN),
        ("attached|connected|fixed|mounted|hinged|fitted|joined to|on", _R.ATTACHED_TO),
        ("belonging to", _R.ATTACHED_TO),
        ("on|in|inside|within|of|at|with", _R.ATTACHED_TO),
        ("that|which is on|in|of|at|inside", _R.ATTACHED_TO),
        ("that 's on|in|of|at|inside", _R.ATTACHED_TO),
    ]
)
"""Relation phrases → relation. "before" is one only after a noun ("the mat before the door");
at clause level it orders stages. "of"/"on"/"in"/"with" give attached_to (bare "of the fridge" names
the owner instead, see the parser)."""

ATTACH_WORDS = frozenset({"on", "in", "inside", "within", "of", "at", "with"})

# --------------------------------------------------------------------------------------------------
# Frames said for the whole clause.

FRAME_PHRASES = PhraseTable(
    [
        ("from|in my perspective|viewpoint|view|side|position|pov", Frame.USER),
        ("from my point of view", Frame.USER),
        ("from|in the user 's perspective|viewpoint|view|side", Frame.USER),
        ("from|in the user 's point of view", Frame.USER),
        ("from where i am [standing|sitting]", Frame.USER),
        ("from where i stand|sit|'m", Frame.USER),
        ("as i see it", Frame.USER),
        ("as i look at it", Frame.USER),
        ("relative to me", Frame.USER),
        ("from|in its|their own perspective|viewpoint|view|side", Frame.OBJECT),
        ("from its|their own point of view", Frame.OBJECT),
        ("from|in the object 's perspective|viewpoint|view", Frame.OBJECT),
        ("relative to itself|it", Frame.OBJECT),
        ("from|in the camera|viewer 's perspective|viewpoint|view", Frame.CAMERA),
        ("from|in your perspective|viewpoint|view|pov", Frame.CAMERA),
        ("from your point of view", Frame.CAMERA),
        ("from the front", Frame.CAMERA),
        ("as seen from the front", Frame.CAMERA),
        ("facing it", Frame.CAMERA),
    ]
)
"""Clause-level frame phrases ("from my point of view", "from its own perspective")."""

POV_WORDS = frozenset({"perspective", "viewpoint", "view", "pov", "point"})
"""Nouns after "from the X's" that make the possessor's frame the clause frame."""

# --------------------------------------------------------------------------------------------------
# Amounts. Endpoint phrases, vague amounts (keys of ``ParserConfig`` vague fractions), and markers
# that make an amount relative ("by", "more") or absolute ("to", "at").

ENDPOINT_PHRASES = PhraseTable(
    [
        ("fully|completely|entirely|totally|wholly|maximally|full|wide|max", None),
        ("all the way", None),
        ("the whole|entire|full way", None),
        ("as far|much|wide as possible", None),
        ("as far|much|wide as it|they can|will|would|does|do [go]", None),
        ("as far|much|wide as it|they goes|go", None),
        ("to the max|maximum|end|limit|stop|extreme", None),
        ("to its|their max|maximum|end|limit|limits|stop|extreme", None),
        ("to max|maximum|full", None),
        ("the max|maximum", None),
        ("until it|they stops|stop", None),
        ("until the end", None),
    ]
)

VAGUE_PHRASES = PhraseTable(
    [
        ("a crack", "crack"),
        ("a [tiny|wee|little|small] crack|sliver|hair|smidge|smidgen|touch|tad|fraction|notch|nudge", "slight"),
        ("a tiny|wee bit", "slight"),
        ("slightly|barely|marginally|minimally|fractionally|lightly", "slight"),
        ("just a [little] bit|touch|tad|little", "slight"),
        ("a little [bit|way|more]", "little"),
        ("a bit|little", "little"),
        ("a small|little amount", "little"),
        ("some", "some"),
        ("somewhat|moderately|reasonably", "some"),
        ("a fair bit|amount", "some"),
        ("partially|partly|halfheartedly", "partial"),
        ("part|partial way", "partial"),
        ("partway", "partial"),
        ("part of the way", "partial"),
        ("mostly|largely|mainly", "mostly"),
        ("most of the way", "mostly"),
        ("almost|nearly|practically|virtually fully|completely|entirely", "nearly"),
        ("almost|nearly all the way", "nearly"),
        ("nearly|almost", "nearly"),
        ("a lot|ton|bunch", "lot"),
        ("a good bit|deal|amount", "lot"),
        ("quite|rather a bit|lot", "lot"),
        ("much|lots|far", "lot"),
    ]
)

HALF_WORDS = PhraseTable([("halfway|midway|half-way|half", 0.5), ("half|mid way", 0.5)])

REL_PRE = PhraseTable(
    [
        ("by", None),
        ("by another|an|a [extra|additional|further]", None),
        ("another|extra|additional|further", None),
        ("an|a extra|additional|further|more", None),
        ("a further", None),
        ("some more", None),
    ]
)
"""Words before an amount that make it relative ("by 20°", "another 15 degrees")."""

REL_POST = PhraseTable(
    [
        ("more|further|farther|extra|additional|wider|beyond", 1.0),
        ("less|fewer|narrower", -1.0),
        ("from where it|they is|are [now]", 1.0),
        ("relative to where it|they is|are [now]", 1.0),
        ("from where it 's [now]", 1.0),
        ("from where it|they currently is|are", 1.0),
        ("from its|their current|present position|state|angle|setting|location", 1.0),
        ("from the current position|state|angle|setting|location", 1.0),
        ("from here|now", 1.0),
        ("past|beyond where it|they is|are [now]", 1.0),
        ("than now|before", 1.0),
        ("more than now|before", 1.0),
        ("more than it|they is|are [now]", 1.0),
    ]
)
"""Words after an amount that make it relative; the payload is its sign ("5 cm less" → −)."""

ABS_PRE = PhraseTable(
    [
        ("to|at|until|till|til|unto", None),
        ("up to", None),
        ("so it is|'s", None),
        ("so that it is|'s", None),
        ("until it is|'s", None),
        ("to be", None),
    ]
)
"""Words before an amount that make it a position ("to 30%", "at 45 degrees")."""

HEDGES = frozenset({"about", "around", "approximately", "roughly", "circa", "approx", "exactly",
                    "precisely", "just", "only", "like", "maybe", "perhaps", "some", "nearly",
                    "almost", "over"})  # fmt: skip
"""Words before an amount that do not change it ("about 30 degrees")."""

OF_WAY = PhraseTable(
    [
        ("of the way|range|travel|distance|path [open|closed|shut|out|in]", None),
        ("of its|their range|travel|way|motion|opening", None),
        ("of the|its full|maximum|max|total range|travel|way|opening", None),
        ("of full|max|maximum|fully", None),
        ("the way", None),
        ("way", None),
    ]
)
"""After a number: it is a fraction of the range ("a quarter of the way", "30% of its travel")."""

TURN_NOUNS = PhraseTable([("full turn|rotation|revolution|circle|spin", 1.0)])
""""a full turn": one turn, 2π rad."""

# --------------------------------------------------------------------------------------------------
# Determiners, quantifiers, pronouns, conjunctions, negation.

DETS: dict[str, Frame | None] = {"the": None, "a": None, "an": None, "this": None, "that": None,
                                 "these": None, "those": None, "your": None, "our": None,
                                 "my": Frame.USER, "its": Frame.OBJECT, "their": Frame.OBJECT,
                                 "his": Frame.OBJECT, "her": Frame.OBJECT, "said": None,
                                 "yon": None}  # fmt: skip
"""Determiner → frame it sets for the modifiers after it ("my left door", "its left door")."""
PLURAL_DETS = frozenset({"these", "those"})

QUANTS: dict[str, int | None] = {"all": None, "every": None, "each": None, "both": 2, "any": None,
                                 "everything": None, "everyone": None, "either": None}  # fmt: skip
"""Quantifier → count it implies; every one marks the directive plural (except "either")."""

PRONOUNS: dict[str, bool] = {"it": False, "them": True, "they": True, "itself": False,
                             "themselves": True, "this": False, "that": False, "these": True,
                             "those": True, "same": False}  # fmt: skip
"""Pronoun → plural. Demonstratives are pronouns only when no noun follows."""

PRO_ONE = frozenset({"one", "ones"})
OTHER_WORDS = frozenset({"other", "others", "remaining", "rest", "another"})

CONJ_WORDS = frozenset({"and", "or", "plus", "&", "+", "but", ",", "nor", "n"})
CONJ_PHRASES = PhraseTable(
    [
        ("as well as", None),
        ("along with", None),
        ("together with", None),
        ("and also|too", None),
        ("and or", None),
        ("in addition to", None),
    ]
)

NEG_WORDS = frozenset({"not", "never", "except", "excluding", "without", "dont", "nor"})
NEG_PHRASES = PhraseTable([("don|do|doesn|didn|won 't", None), ("do not", None), ("but not", None),
                           ("other than", None), ("apart from", None), ("except for", None)])  # fmt: skip

# --------------------------------------------------------------------------------------------------
# Stage markers. SEQ_PHRASES start a later stage; FIRST_PHRASES open the first one; SUB_PHRASES are
# subordinators that reorder ("after opening the door, close the drawer").

SEQ_PHRASES = PhraseTable(
    [
        ("[and] then|afterwards|afterward|subsequently|later|thereafter", None),
        ("[and] after that|this|which", None),
        ("[and] once|when that|this|it 's|is done|finished|complete|over", None),
        ("[and] once|when done|finished|complete", None),
        ("[and] when you 're|are done|finished", None),
        ("[and] followed by", None),
        ("[and] finally|lastly|eventually|next", None),
        ("[and] second|secondly|third|thirdly|fourth|fourthly", None),
        ("and next", None),
        ("after|once you 've|have done that|this", None),
        ("as a next|second|final step", None),
        ("as the next|second|final step", None),
        ("in the end", None),
    ]
)
CLAUSE_ONLY_SEQ = frozenset({"next", "second", "secondly", "third", "thirdly", "fourth", "fourthly",
                             "finally", "lastly", "later"})  # fmt: skip
"""Markers that only count at the start of a clause (else "next to", "the second drawer"...)."""

FIRST_PHRASES = PhraseTable(
    [
        ("first|firstly|initially|beforehand", None),
        ("first of all", None),
        ("to start|begin [with]", None),
        ("start|begin by|with", None),
        ("as a first step", None),
        ("as the first step", None),
    ]
)

SUB_PHRASES = PhraseTable(
    [
        ("before", "before"),
        ("prior to", "before"),
        ("after|once|when|following", "after"),
        ("as soon as", "after"),
        ("while|whilst|as", "while"),
    ]
)
SIMUL_PHRASES = PhraseTable(
    [
        ("[and] at the same time", None),
        ("[and] simultaneously|meanwhile|concurrently", None),
        ("[and] in parallel", None),
    ]
)

# --------------------------------------------------------------------------------------------------
# Fillers: politeness, hedges, manner adverbs, pronouns of address, copulas.

FILLERS = frozenset(
    """please pls plz kindly could can would will you u ya i we us me let lets go ahead just now also
    too hey hi hello ok okay okey alright thanks thank thx cheers robot computer assistant sir mind try
    attempt do so um uh uhm er well yes yeah sure gently slowly quickly carefully softly firmly
    immediately soon again is are am was were being been remains stays stay remain should must shall
    might may really actually simply basically quick fast careful gentle smoothly slow swiftly
    manually kind enough nice oh 'm 're 've 'll 'd here there be what whats how why who where twice thrice wait pause""".split()
)
"""Words skipped wherever they do not fill a slot ("could you please", "gently", "for me")."""

FILLER_PHRASES = PhraseTable(
    [
        ("for me|us", None),
        ("if you can|could|would", None),
        ("if you don 't mind", None),
        ("if possible", None),
        ("right now|away", None),
        ("make sure [to|that]", None),
        ("be sure [to]", None),
        ("be so kind as to", None),
        ("would you be so kind as to", None),
        ("i 'd|would like you to", None),
        ("i want|need you to", None),
        ("go ahead and", None),
        ("time to", None),
        ("help me", None),
        ("thank you", None),
        ("at once", None),
        ("a little|bit slowly|gently", None),
        ("the whole time", None),
        ("all the time", None),
        ("at all times", None),
        ("for now|good", None),
        ("for a moment|second|bit|while", None),
    ]
)

TIME_WORDS = frozenset({"second", "seconds", "sec", "secs", "s", "minute", "minutes", "min", "mins",
                        "moment", "moments", "ms", "millisecond", "milliseconds"})
"""Durations ("wait 2 seconds") are skipped: the parser has no timing slot."""

COPULAS = frozenset({"is", "are", "be", "'s", "stays", "remains", "was", "being"})

STACKED_HEADS = frozenset({"drawer", "shelf", "tray", "rack", "basket", "bin", "compartment", "tier",
                           "level", "layer", "deck", "crisper", "rung", "slot"})  # fmt: skip
"""Heads that usually form a vertical stack: their default ordinal counts from the top."""

# --------------------------------------------------------------------------------------------------
# Nouns and adjectives.

NOUNS = frozenset(
    """door drawer lid cabinet cupboard fridge refrigerator freezer oven microwave dishwasher washer
    dryer wardrobe closet dresser desk table chest box bin can trash rubbish garbage basket shelf rack
    tray handle knob button switch dial lever tap faucet spout valve hinge latch lock key panel flap
    hatch cover cap top bottom side front back base body frame case casing shell housing window
    pane glass screen display laptop monitor computer keyboard phone camera lens stapler pot pan kettle
    kettle toaster blender mixer jar bottle cup mug bowl sink counter drawer slider slide rail track
    knife blade scissors glasses eyeglasses temple arm leg wheel caster wheelchair chair seat backrest
    stool bench bed headboard sofa couch lamp light bulb fan vent hood range stove hob cooktop burner
    grill grate burner plate printer scanner copier safe vault locker cooler icebox pantry larder
    mailbox letterbox suitcase luggage bag trunk boot bonnet car truck garage gate fence shutter blind
    curtain louver louvre grille grill flap tab tongue pedal trigger plunger piston crank shaft axle
    gear pulley spring rod pole bar beam strut stand tripod mount bracket clamp clip hook peg pin
    bolt nut screw toilet seat tank cistern bathtub shower mirror vanity medicine nightstand sideboard
    credenza bureau armoire hutch buffet console cart trolley stroller crib cradle piano keyboard
    organ guitar drum speaker radio television tv remote controller joystick mouse notebook book
    folder binder file tool toolbox kit case tin container dispenser feeder cage crate pallet ladder
    step stair staircase railing banister balcony porch deck roof chimney skylight attic basement
    tower power column post pillar wall ceiling floor room kitchen bathroom bedroom office
    compartment section unit module portion piece part component element segment bay cell pocket
    slot hole opening aperture mouth neck nozzle hose pipe tube cord cable wire chain rope strap
    belt buckle zipper zip velcro magnet sensor indicator gauge meter timer clock watch alarm bell
    buzzer keypad pushbutton toggle rocker paddle wing fin flap leaf hinge visor shield guard
    grate filter tray crisper bucket pail mop broom brush sponge towel rack hanger rod stopper
    plug cork spigot tap mixer showerhead nob grip hilt tip point edge corner rim lip ledge
    flange skirt apron kickplate plinth pedestal platform tabletop worktop countertop island
    bar stool cabinetry drawerfront facade fascia bezel knob dome globe sphere cube block
    cylinder cone ring disc disk wheel tyre tire spoke hub cap hubcap pot pan skillet wok
    tong tongs pliers clamp vise vice saw drill hammer wrench spanner ruler scale balance
    oven door display window thing object item stuff lamp shade shades fixture unit appliance
    machine device gadget system mechanism assembly one""".split()
) - {"one"}

INVARIANT_NOUNS = frozenset({"glasses", "eyeglasses", "scissors", "pliers", "tongs", "lens", "series",
                             "chassis", "species", "trousers", "pants", "shorts", "goggles",
                             "binoculars", "tweezers", "clothes", "news", "gas", "bus", "canvas",
                             "atlas", "shades", "stairs", "headphones", "earphones", "premises"})  # fmt: skip
IRREGULAR_PLURALS = {"shelves": "shelf", "knives": "knife", "leaves": "leaf", "halves": "half",
                     "wolves": "wolf", "feet": "foot", "teeth": "tooth", "men": "man", "women": "woman",
                     "children": "child", "mice": "mouse", "indices": "index", "vertices": "vertex",
                     "axes": "axis", "dice": "die", "loaves": "loaf", "calves": "calf",
                     "scarves": "scarf", "hooves": "hoof", "lives": "life", "wives": "wife"}  # fmt: skip


def singular(word: str) -> tuple[str, bool]:
    """Singular of a noun and whether ``word`` was plural ("shelves" → ("shelf", True))."""
    if word in INVARIANT_NOUNS or len(word) <= 3:
        return word, False
    if word in IRREGULAR_PLURALS:
        return IRREGULAR_PLURALS[word], True
    if word.endswith("ies") and len(word) > 4:
        return word[:-3] + "y", True
    if word.endswith(("ches", "shes", "sses", "xes", "zzes")):
        return word[:-2], True
    if word.endswith("s") and not word.endswith(("ss", "us", "is", "as", "'s", "ous")):
        return word[:-1], True
    return word, False


ATTRIBUTES = frozenset(
    """small smaller smallest little tiny mini miniature large larger largest big bigger biggest huge
    giant enormous wide wider widest narrow narrower narrowest tall taller tallest short shorter
    shortest long longer longest thin thinner thick thicker deep deeper shallow flat curved round
    rounded circular square rectangular oval oblong cylindrical triangular hexagonal octagonal
    spherical conical glass glazed wooden wood timber oak pine walnut metal metallic steel stainless
    iron aluminum aluminium chrome brass copper bronze plastic acrylic rubber ceramic porcelain
    marble stone granite leather fabric cloth mesh wire wicker transparent clear frosted tinted
    mirrored opaque translucent white black red green blue yellow orange purple violet pink brown
    grey gray silver gold golden beige cream tan navy teal turquoise maroon dark light bright pale
    shiny matte glossy polished painted striped patterned dotted plain textured ornate decorative
    main primary secondary auxiliary spare extra additional double single twin dual triple sliding
    hinged swinging rotating revolving folding pullout sliding movable moving fixed static
    locked unlocked empty full heavy lighter light sturdy new old modern vintage antique rusty clean
    dirty broken working functional hidden visible recessed protruding raised sunken flush built
    integrated freestanding electric electronic digital manual automatic mechanical magnetic
    handled handleless knobbed louvred louvered slatted paneled panelled vented perforated
    hot cold cool warm frozen upright horizontal vertical diagonal angled tilted slanted open
    opened closed shut ajar same good hard firm strong decent proper""".split()
) - {"same", "open", "opened", "closed", "shut", "ajar"}
"""Non-spatial adjectives. "open"/"closed" are attributes only inside a noun phrase ("the open
drawer"); the parser handles them there, so they are not listed."""
STATE_ATTRIBUTES = frozenset({"open", "opened", "closed", "shut", "ajar"})

ADJ_SUFFIXES = ("ful", "ous", "ive", "less", "able", "ible", "ish", "ic")
"""Suffixes that mark an unknown word before a noun as an attribute rather than part of the head."""

# --------------------------------------------------------------------------------------------------
# Tag table and typo correction.

TAGS: dict[str, int] = {}


def _tag(words, bit: int) -> None:
    for w_ in words:
        TAGS[w_] = TAGS.get(w_, 0) | bit


_tag(VERBS, VERB)
_tag(NOUNS, NOUN)
_tag(MODIFIERS, MOD)
_tag(ATTRIBUTES | STATE_ATTRIBUTES, ATTR)
_tag(DETS, DET)
_tag(QUANTS, QUANT)
_tag(PRONOUNS, PRON)
_tag(ORDINALS, ORD)
_tag(("last", "final", "penultimate"), ORD)
_tag(NUMBER_WORDS | {"a", "an"}, NUMW)
_tag(UNITS, UNIT)
_tag(PERCENT_WORDS, UNIT)
_tag(CONJ_WORDS | CONJ_PHRASES.first_words(), CONJ)
_tag(FILLERS, FILL)
_tag(PARTICLES, PART)
_tag(RELATION_PHRASES.first_words() | POSITION_PHRASES.first_words(), PREP)
_tag(SEQ_PHRASES.first_words() | FIRST_PHRASES.first_words() | SUB_PHRASES.first_words(), SEQ)
_tag(ENDPOINT_PHRASES.first_words() | VAGUE_PHRASES.first_words() | HALF_WORDS.first_words(), AMT)
_tag(NEG_WORDS | NEG_PHRASES.first_words(), NEG)
_tag(("few", "several"), AMT)
_tag(REL_PRE.first_words() | REL_POST.first_words() | ABS_PRE.first_words() | HEDGES, MARK)
_tag(PRO_ONE | OTHER_WORDS, PRON)
_tag((",", ".", ";", "!", "?", ":", "#", "'s", "'t"), PUNCT)

_VOCAB = (
    set(VERBS) | NOUNS | set(MODIFIERS) | ATTRIBUTES | STATE_ATTRIBUTES | set(ORDINALS)
    | set(CARDINALS) | set(FRACTION_WORDS) | set(UNITS) | set(PARTICLES) | PERCENT_WORDS
    | RELATION_PHRASES.words() | ENDPOINT_PHRASES.words() | VAGUE_PHRASES.words() | SEQ_PHRASES.words()
    | FIRST_PHRASES.words() | FILLERS | set(QUANTS) | set(PRONOUNS) | OTHER_WORDS | SUPERLATIVE_PREFIX
    | POSITION_PHRASES.words() | FRAME_PHRASES.words() | REL_POST.words() | HALF_WORDS.words()
    | {"please", "halfway", "percent", "degrees", "clockwise", "counterclockwise", "anticlockwise"}
    | {"number", "no", "nr", "num", "counting", "starting", "counted", "numbered", "end"} | TIME_WORDS
    | DIRECTION_PHRASES.words() | NEG_PHRASES.words() | CONJ_PHRASES.words() | FILLER_PHRASES.words()
    | SIMUL_PHRASES.words() | SUB_PHRASES.words() | ABS_PRE.words() | REL_PRE.words() | OF_WAY.words()
    | TURN_NOUNS.words() | MODIFIER_PHRASES.words() | NEG_WORDS | CONJ_WORDS
)
PHRASE = 1048576
"""Bit of words that only occur inside phrases ("way" in "all the way"): known, never corrected."""
for _w in _VOCAB:
    if not TAGS.get(_w):
        TAGS[_w] = PHRASE
_NEVER_PRODUCED = {"feet", "foot", "revs", "rads", "cms", "degs", "rev", "yon", "said", "hind", "fore", "thx",
                   "wee", "til", "unto", "nob", "nor", "pct", "approx", "circa", "pov", "ton", "men"}
CORRECTABLE = frozenset(w_ for w_ in _VOCAB if w_.isalpha() and len(w_) >= 3 and w_ not in _NEVER_PRODUCED)
"""Words typo correction may produce; shorter words have too many one-edit neighbours."""

MISSPELLINGS = {"teh": "the", "hte": "the", "th": "the", "adn": "and", "nad": "and", "an d": "and",
                "ot": "to", "fo": "of", "ti": "it", "tis": "this", "opn": "open", "clos": "close"}  # fmt: skip
"""Frequent short misspellings that edit-distance correction leaves alone (too short to be safe)."""

_PRIORITY = (VERB, PART, MOD, AMT, SEQ, ORD, NUMW, UNIT, ATTR, NOUN, FILL)

_DELETES: dict[str, list[str]] = {}
for _w in sorted(CORRECTABLE):
    for _k in range(len(_w)):
        _DELETES.setdefault(_w[:_k] + _w[_k + 1 :], []).append(_w)


def _osa_le1(a: str, b: str) -> bool:
    """Whether the optimal-string-alignment distance of a and b is at most 1."""
    la, lb = len(a), len(b)
    if abs(la - lb) > 1:
        return False
    i = 0
    m = min(la, lb)
    while i < m and a[i] == b[i]:
        i += 1
    if la == lb:
        if a[i + 1 :] == b[i + 1 :]:
            return True  # one substitution (or equal)
        return i + 1 < la and a[i] == b[i + 1] and a[i + 1] == b[i] and a[i + 2 :] == b[i + 2 :]
    if la > lb:
        return a[i + 1 :] == b[i:]
    return a[i:] == b[i + 1 :]


_CORRECTION_CACHE: dict[str, str | None] = {}
_CACHE_MAX = 4096


def correct(word: str) -> str | None:
    """Lexicon word within one edit (insertion, deletion, substitution, transposition) of ``word``.

    Only for words not in the lexicon. Candidates come from a deletion-neighbourhood index built at
    import, so a lookup costs len(word) + 1 dict probes. Ties go to the more specific word class
    (verb, particle, modifier, amount...); words under 3 letters and results under 3 letters are left
    alone, and a 3-letter word is only corrected by insertion ("dor" → "door").
    """
    if word in _CORRECTION_CACHE:
        return _CORRECTION_CACHE[word]
    result = MISSPELLINGS.get(word)
    if result is None and 3 <= len(word) <= 24 and word.isalpha():
        cands: set[str] = set(_DELETES.get(word, ()))
        for k in range(len(word)):
            d = word[:k] + word[k + 1 :]
            if d in CORRECTABLE:
                cands.add(d)
            cands.update(_DELETES.get(d, ()))
        best = None
        best_key = None
        for c in cands:
            if len(word) == 3 and len(c) != 4:
                continue
            tags = TAGS.get(c, 0)
            if tags & NOUN and not tags & ~(NOUN | PHRASE) and len(c) <= len(word) and len(word) < 5:
                continue  # "cafe" is not a typo of "cage": short nouns are only completed ("dor")
            if not _osa_le1(word, c):
                continue
            rank = next((r for r, bit in enumerate(_PRIORITY) if tags & bit), len(_PRIORITY))
            # Omitted letters are the commonest typo: prefer completing the word ("drawr" → drawer).
            key = (len(c) < len(word), rank, c)
            if best_key is None or key < best_key:
                best, best_key = c, key
        result = best
    if len(_CORRECTION_CACHE) < _CACHE_MAX:
        _CORRECTION_CACHE[word] = result
    return result
