"""Phrase tables of the parser: multi-word relations, positions, directions, frames, amounts, markers.

A table maps token tuples to a payload. Patterns are written compactly (``a|b`` alternatives, ``[x]``
optional) and expanded once at import; lookup at a position is keyed by the first two tokens and
returns the longest phrase, so it costs two dict probes and a short scan.
"""

from __future__ import annotations

import itertools

from .graph import Frame, RelationType

__all__ = ["expand", "PhraseTable"]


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
        if i >= n:
            return None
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
        (f"on|at|in the [far|very|extreme] {_SIDES} {_SIDES} [hand] [side|end|edge|part|corner]", (None,)),
        (f"on|at|in my [far|very] {_SIDES} {_SIDES} [side|corner]", (Frame.USER,)),
        (f"on|at|in my [far|very] {_SIDES} [hand] [side]", (Frame.USER,)),
        (f"on|at|in your [far|very] {_SIDES} [hand] [side]", (Frame.CAMERA,)),
        (f"on|at|in its|their [far|very] {_SIDES} [hand] [side]", (Frame.OBJECT,)),
        ("on top", (None,)),
        ("up top", (None,)),
        ("in front", (None,)),
        ("in back", (None,)),
        ("in between", (None,)),
        ("furthest|farthest|most to the left|right", (None,)),
        ("closest|nearest|next|close|near|lowest [to] the floor|ground|ceiling", (None,)),
        (f"in|on|along|from the [far|very] {_SIDES} row|column|stack|tier|shelf", (None,)),
        ("at|near floor|ground level", (None,)),
        ("at|on both|either|each end|ends|side|sides|extreme|extremes", (None,)),
        ("at|on the ends|extremes|outside|edges", (None,)),
        ("at the [very|far] end|edge", (None,)),
    ]
)
"""Positional phrases after a noun ("the door on the left", "the drawer at the top", "on my left",
"the drawer on the bottom right", "in the top left corner",
"the drawer closest to the floor"). The side words inside are read back from the tokens (the floor
and the ground are the bottom, the ceiling the top); the payload is the frame they set (or None)."""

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
        ("as far|much|wide|high|low as", _R.MATCHES),
        ("to|at the same angle|position|place|amount|extent|opening|height|level|setting|point as", _R.MATCHES),
        ("the same [amount|way|distance|angle|position|extent|opening] as", _R.MATCHES),
        ("[just] like", _R.MATCHES),
        ("to match", _R.MATCHES),
        ("than", _R.MATCHES),  # "a bit more than the left one": a step from where that part stands
        ("matching", _R.MATCHES),
        ("furthest|farthest [away] from", _R.FAR_FROM),
        ("most distant from", _R.FAR_FROM),
        ("[directly] diagonal|diagonally [across|opposite] from|to", _R.DIAGONAL_TO),
        ("[directly] diagonally across|opposite", _R.DIAGONAL_TO),
        ("catty|kitty|cater corner [from|to]", _R.DIAGONAL_TO),
        ("cattycorner|kittycorner|catercorner [from|to]", _R.DIAGONAL_TO),
        ("[directly|immediately|just|right] in front of", _R.IN_FRONT_OF),
        ("[directly|immediately|just|right] behind", _R.BEHIND),
        ("[directly|immediately|just|right] in back of", _R.BEHIND),
        ("[right] [in] between|betwixt", _R.BETWEEN),
        ("attached|connected|fixed|mounted|hinged|fitted|joined to|on", _R.ATTACHED_TO),
        ("belonging to", _R.ATTACHED_TO),
        ("on|in|inside|within|of|at|with|to", _R.ATTACHED_TO),
        ("off [of]", _R.ATTACHED_TO),
        ("that|which is on|in|of|at|inside", _R.ATTACHED_TO),
        ("that 's on|in|of|at|inside", _R.ATTACHED_TO),
        ("that|which has|have", _R.ATTACHED_TO),
    ]
)
"""Relation phrases → relation. "before" is one only after a noun ("the mat before the door");
at clause level it orders stages. "of"/"on"/"in"/"with" give attached_to (bare "of the fridge" names
the owner instead, see the parser)."""

ATTACH_WORDS = frozenset({"on", "in", "inside", "within", "of", "at", "with"})

LACKING_PHRASES = PhraseTable(
    [
        ("without", True),
        ("with no", True),
        ("that|which has|have no", True),
        ("that|which doesn|don 't have", True),
        ("that|which doesn|dont have", True),
        ("that|which does|do not have", True),
    ]
)
"""After a noun, a part the named one does not carry: "the drawer without a handle", "the door with no
knob" (``Directive.lacks``)."""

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

ENDPOINT_PHRASES = PhraseTable(
    [
        ("fully|completely|entirely|totally|wholly|maximally|full|wide|max", None),
        ("all the way", None),
        ("the whole|entire|full way", None),
        ("the rest|remainder of the way", None),
        ("as far|much|wide as possible", None),
        ("as far|much|wide as it|they can|will|would|does|do [go]", None),
        ("as far|much|wide as it|they goes|go", None),
        ("to the max|maximum|end|limit|stop|extreme", None),
        ("to its|their max|maximum|end|limit|limits|stop|extreme", None),
        ("to max|maximum|full", None),
        ("to|on [the|its|their] high|highest [setting|position|level|heat|power|speed|flame]", None),
        ("on max|maximum|full [setting|position|level|heat|power|speed|flame]", None),
        ("the max|maximum", None),
        ("until|till|til it|they stops|stop|cannot", None),
        ("until|till|til it|they can|won|doesn|don 't [go|move] [any] [further|farther|more]", None),
        ("until|till|til it|they will|can go|move no further|farther|more", None),
        ("until|till|til the|its|their end|stop|limit", None),
    ]
)

POSE_PHRASES = PhraseTable(
    [
        ("[into|in] [the|an|a] upright|vertical [position|pose|angle]", "upright"),
        ("vertically", "upright"),
        ("straight up and down", "upright"),
        ("[at|to] perpendicular|perpendicularly", "perpendicular"),
    ]
)
"""Positions named by the part's pose ("open the lid until it is upright", "set the screen vertical");
"perpendicular" is read as 90° open."""

BEFORE_PHRASES = PhraseTable(
    [
        (f"{lead} it|they {was} {when}", "before")
        for lead in ("[to] where", "[to] how", "[to] the way", "as")
        for was in ("was|were|started", "used to be")
        for when in (("before|originally|earlier|initially",) if lead == "as" else ("[before|originally|earlier|initially]",))
    ]
    + [
        ("[to] where|how|the way it|they was|were|started at first", "before"),
        ("[to] where|how|the way it|they was|were|started to begin with", "before"),
        ("[to] its|their|the original|previous|initial|starting|old|former|earlier position|place|spot|state|angle"
         "|pose|setting|positions|places|spots|states|angles", "before"),
        ("[to] where it|they came from", "before"),
    ]
)
"""Where a part stood when the command began ("put it back where it was", "return the door to its
original position", "put them back the way they were")."""

LOW_END_PHRASES = PhraseTable(
    [
        ("to [the|its|their] min|minimum|lowest|zero [setting|position|level|heat|power|speed|flame]", None),
        ("on [the|its|their] min|minimum|lowest [setting|position|level|heat|power|speed|flame]", None),
        ("to|on [the|its|their] low [setting|position|level|heat|power|speed|flame]", "low"),
    ]
)
"""The low end of a range ("turn the dial to zero", "set the knob to the minimum"): 0 % of the way;
the "low" setting ("turn the burner to low"), which is on, ``ParserConfig.setting_low`` of it."""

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
        ("to|at an angle of", None),
        ("up to", None),
        ("so it is|'s", None),
        ("so that it is|'s", None),
        ("until it is|'s", None),
        ("until|so [that] it|they stands|stand|sits|sit|points|point", None),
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

NEG_PHRASES = PhraseTable([("don|do|doesn|didn|won 't", None), ("do not", None), ("but not", None),
                           ("isn|aren|wasn|weren 't", None),
                           ("other than", None), ("apart from", None), ("except for", None),
                           ("rather than", None), ("instead of", None),
                           ("without touching|moving|disturbing|changing|bumping|opening|closing", None),
                           ("bigger|larger|smaller|taller|shorter|longer|narrower than", None)])  # fmt: skip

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

FIRST_PHRASES = PhraseTable(
    [
        ("first|firstly|initially|beforehand", None),
        ("first of all", None),
        ("to start|begin [with]", None),
        ("start|begin by|with", None),
        ("as a first step", None),
        ("as the first step", None),
        ("before that|this|then", "before"),
        ("before doing that|this", "before"),
        ("before you do that|this", "before"),
        ("prior to that|this", "before"),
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

CORRECTION_PHRASES = PhraseTable(
    [
        ("no|nope|nah", None),
        ("wait|oops|whoops|sorry|actually|correction", None),
        ("hold on", None),
        ("i mean|meant [to] [say]", None),
        ("or rather", None),
        ("make|change that|it [to]", None),
        ("scratch that", None),
    ]
)
"""Words after a break that take back what was just said and say it again ("open the left door, no,
the right door", "open it 45 degrees, wait, make that 60", "... sorry, I mean the bottom one");
several may follow one another, with commas between."""

FILLER_PHRASES = PhraseTable(
    [
        ("for me|us", None),
        ("that|which opens|open|moves|move", None),  # "open everything that opens": whatever moves
        ("if it|they is|are not already|yet", None),  # "open the drawer if it isn't already": no more than the order
        ("if it|they isn|aren 't already|yet", None),
        ("unless it|they already is|are", None),
        ("unless it|they is|are|'s already", None),
        ("if not already", None),
        ("if needed|necessary|required", None),
        ("as it|they is|are|was|were", None),  # "leave the drawer as it is": as it stands
        ("as is", None),
        ("where it|they is|are", None),
        ("alone|untouched|unchanged|be", None),
        ("that|which can|will open|move", None),
        ("that|which can|will be opened|moved", None),
        ("if you can|could|would", None),
        ("if you don 't mind", None),
        ("if possible", None),
        ("is it possible to", None),
        ("would it be possible to", None),
        ("is there a way to", None),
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
        ("in [the] reverse|opposite order", None),  # not read: the parts move together
        ("in reverse", None),
        ("one by|after one from [the] left|right|top|bottom to [the] right|left|bottom|top", "turn"),
        ("one at a time from [the] left|right|top|bottom to [the] right|left|bottom|top", "turn"),
        ("in turn|order|sequence|succession from [the] left|right|top|bottom to [the] right|left|bottom|top", "turn"),
        ("one by|after one from [the] left|right|top|bottom [one|end|side|up|down]", "turn"),
        ("one at a time from [the] left|right|top|bottom [one|end|side|up|down]", "turn"),
        ("in turn|order|sequence|succession from [the] left|right|top|bottom [one|end|side|up|down]", "turn"),
        ("from [the] left|right|top|bottom [end|side] one by|after one", "turn"),
        ("from [the] left|right|top|bottom [end|side] one at a time", "turn"),
        ("from [the] left|right|top|bottom [end|side] in turn|order|sequence|succession", "turn"),
        ("one by|after one", "turn"),
        ("one at a time", "turn"),
        ("one after [the] other|another", "turn"),
        ("in turn|order|sequence|succession", "turn"),
        ("from [the] left|right|top|bottom to [the] right|left|bottom|top", "turn"),
        ("from [the] bottom|top up|down|upwards|downwards", "turn"),
        ("starting from|at|with the left|right|top|bottom [one]", "turn"),
    ]
)
