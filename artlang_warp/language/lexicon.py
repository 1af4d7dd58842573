"""The parser's closed-class lexicon: word classes, verbs, particles, spatial words, nouns, tags.

Everything here is data built once at import. Head nouns are open-vocabulary: ``NOUNS`` only lists
common part and object nouns so that typo correction never "corrects" them ("oven" is one edit from
"open", "rack" from "back") and so that verb/noun homographs ("the tap", "the switch") read as nouns
after a determiner. ``TAGS`` gives every known word its classes as bits. The multi-word tables live
in ``phrasebook`` and are re-exported here, so the parser reads one namespace.
"""

from __future__ import annotations

from .graph import Frame
from .numbers import CARDINALS, FRACTION_WORDS, NUMBER_WORDS, ORDINALS, PERCENT_WORDS, UNITS
from .phrasebook import (  # noqa: F401 - re-exported
    ABS_PRE,
    ATTACH_WORDS,
    BEFORE_PHRASES,
    CONJ_PHRASES,
    CORRECTION_PHRASES,
    DIRECTION_PHRASES,
    ENDPOINT_PHRASES,
    LOW_END_PHRASES,
    POSE_PHRASES,
    FILLER_PHRASES,
    FIRST_PHRASES,
    FRAME_PHRASES,
    HALF_WORDS,
    HEDGES,
    LACKING_PHRASES,
    MODIFIER_PHRASES,
    NEG_PHRASES,
    OF_WAY,
    POSITION_PHRASES,
    POV_WORDS,
    REL_POST,
    REL_PRE,
    RELATION_PHRASES,
    SEQ_PHRASES,
    SIDE_WORDS,
    SIMUL_PHRASES,
    SUB_PHRASES,
    TURN_NOUNS,
    VAGUE_PHRASES,
    PhraseTable,
    expand,
)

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
PARTICIPLE = 2097152

NP_START = DET | QUANT | PRON | ORD | MOD | ATTR | NOUN
"""Classes that can open a referring expression (besides unknown words, which are open-vocabulary nouns)."""
NP_CONT = MOD | ATTR | NOUN | ORD
"""Classes that continue one (besides unknown words)."""


# --------------------------------------------------------------------------------------------------
# Verbs. Classes: open, close, turn, press (direct); lift/lower (open/close with a default direction);
# push, pull, move, pop, crack, flip (read with their particle); light (leave/get/set...: the action
# comes from a complement such as "open" or an amount).

_VERB_LEMMAS: dict[str, tuple[str, ...]] = {
    "open": ("open", "unfold", "uncover", "unlatch", "unseal", "reopen", "extend", "deploy", "unclose",
             "unshut", "expand", "unzip", "unscrew", "uncap", "unlid", "pry", "prise", "start", "light", "ignite"),
    "close": ("close", "shut", "fold", "retract", "latch", "seal", "slam", "reclose", "stow", "tuck",
              "collapse", "cap", "stop", "cover"),
    "turn": ("turn", "rotate", "twist", "spin", "crank", "wind", "swivel", "pivot", "dial", "revolve",
             "screw"),
    "press": ("press", "depress", "hit", "click", "tap", "toggle", "activate", "trigger", "punch",
              "poke", "actuate", "engage", "squeeze", "step", "stomp", "stamp"),
    "push": ("push", "shove"),
    "pull": ("pull", "yank", "tug", "draw", "jerk"),
    "move": ("move", "slide", "shift", "drag", "swing", "nudge", "roll", "bring", "adjust", "position",
             "reposition", "glide", "tilt", "angle", "rock", "guide", "lean", "return", "reset", "undo",
             "restore", "revert"),
    "lift": ("lift", "raise", "hoist", "elevate"),
    "lower": ("lower", "drop"),
    "pop": ("pop",),
    "crack": ("crack",),
    "flip": ("flip", "flick", "switch"),
    "light": ("leave", "keep", "get", "make", "set", "put", "have", "let", "give", "want", "need",
              "like", "place", "go", "hold", "take", "use", "fling", "throw", "ease", "prop", "wedge",
              "force", "bang", "finish", "complete"),
    # Verbs that name no motion of a joint: known (so never "corrected" into one that does, "hold" is
    # one letter from "fold") but read like an unknown verb.
    "unknown": ("grab", "grasp", "touch", "clean", "wipe", "inspect", "remove", "wash", "lock", "unlock",
                "knock", "kick", "tighten", "loosen", "repair", "paint", "dust", "polish", "examine", "lick",
                "shake", "hug", "bake", "cook", "preheat", "reheat", "boil", "fry", "toast", "defrost", "thaw"),
}  # fmt: skip

_DOUBLING = {"shut", "pop", "tap", "drag", "spin", "flip", "slam", "hit", "set", "put", "get", "let",
             "tug", "cap", "swivel", "dial", "unzip", "jerk", "step"}  # fmt: skip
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
        if _cls != "unknown":  # "washing machine", "cleaning cloth": those gerunds are nouns
            VERBS[_ing(_v)] = (_cls, _v)
VERBS["opens"] = ("open", "open")
VERBS["closes"] = ("close", "close")
VERBS["wanna"] = ("light", "want")

LIGHT_VERBS = frozenset(v for v, (c, _) in VERBS.items() if c == "light")


_IRREGULAR_ED = {"swing": "swung", "slide": "slid", "draw": "drawn", "spin": "spun", "wind": "wound",
                 "bring": "brought", "hit": "hit", "reset": "reset", "shut": "shut", "unshut": "unshut",
                 "drop": "dropped", "stop": "stopped", "uncap": "uncapped", "unlid": "unlidded"}  # fmt: skip


def _ed(v: str) -> str:
    if v in _IRREGULAR_ED:
        return _IRREGULAR_ED[v]
    if v in _DOUBLING and v not in _NO_DOUBLE:
        return v + v[-1] + "ed"
    if v.endswith("e"):
        return v + "d"
    if v.endswith("y") and v[-2:-1] not in "aeiou":
        return v[:-1] + "ied"
    return v + "ed"


PARTICIPLES: dict[str, tuple[str, str]] = {
    _ed(_v): (_cls, _v) for _cls, _lemmas in _VERB_LEMMAS.items() if _cls not in ("light", "unknown") for _v in _lemmas}
"""Past participle → (verb class, lemma) of the motion verbs: the order in "have the drawer pulled out",
"I want the lid lifted", "get the knob turned to the left". "Opened", "closed" and "shut" are states."""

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

# --------------------------------------------------------------------------------------------------
# Relations between entities, as prepositional phrases after a noun.

# --------------------------------------------------------------------------------------------------
# Frames said for the whole clause.

# --------------------------------------------------------------------------------------------------
# Amounts. Endpoint phrases, vague amounts (keys of ``ParserConfig`` vague fractions), and markers
# that make an amount relative ("by", "more") or absolute ("to", "at").

# --------------------------------------------------------------------------------------------------
# Determiners, quantifiers, pronouns, conjunctions, negation.

DETS: dict[str, Frame | None] = {"the": None, "a": None, "an": None, "this": None, "that": None,
                                 "these": None, "those": None, "your": None, "our": None,
                                 "my": Frame.USER, "its": Frame.OBJECT, "their": Frame.OBJECT,
                                 "his": Frame.OBJECT, "her": Frame.OBJECT, "said": None,
                                 "yon": None, "whichever": None, "whatever": None}  # fmt: skip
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
NEG_WORDS = frozenset({"not", "never", "except", "excluding", "without", "dont", "nor"})
# --------------------------------------------------------------------------------------------------
# Stage markers. SEQ_PHRASES start a later stage; FIRST_PHRASES open the first one; SUB_PHRASES are
# subordinators that reorder ("after opening the door, close the drawer").

CLAUSE_ONLY_SEQ = frozenset({"next", "second", "secondly", "third", "thirdly", "fourth", "fourthly",
                             "finally", "lastly", "later"})  # fmt: skip
"""Markers that only count at the start of a clause (else "next to", "the second drawer"...)."""

# --------------------------------------------------------------------------------------------------
# Fillers: politeness, hedges, manner adverbs, pronouns of address, copulas.

FILLERS = frozenset(
    """please pls plz kindly could can would will you u ya i we us me let lets go ahead just now also
    too hey hi hello ok okay okey alright thanks thank thx cheers robot computer assistant sir mind try
    attempt do so um uh uhm er well yes yeah sure gently slowly quickly carefully softly firmly
    immediately soon again is are am was were being been remains stays stay remain should must shall
    might may really actually simply basically quick fast careful gentle smoothly slow swiftly
    manually kind enough nice oh 'm 're 've 'll 'd here there be what whats how why who where twice thrice
    wait pause ever""".split()
)
"""Words skipped wherever they do not fill a slot ("could you please", "gently", "for me")."""

TIME_WORDS = frozenset({"second", "seconds", "sec", "secs", "s", "minute", "minutes", "min", "mins",
                        "moment", "moments", "ms", "millisecond", "milliseconds"})
"""Durations ("wait 2 seconds") are skipped: the parser has no timing slot."""

COPULAS = frozenset({"is", "are", "be", "'s", "stays", "remains", "was", "being"})

COMPONENT_NOUNS = frozenset({"handle", "knob", "pull", "latch", "lock", "hinge", "grip", "catch"})
"""Nouns of small parts mounted on a larger one: in "the left door handle" the side word picks the door."""
COMPONENT_HOSTS = frozenset({"door", "drawer", "lid", "flap", "hatch", "cover", "panel", "gate", "window",
                             "shutter"})  # fmt: skip
"""Parts that carry components: "the left door handle" is the handle on the left door, while "the left
burner knob" stays a knob (knobs sit on a panel, not on the burner)."""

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
    buzzer keypad pushbutton toggle rocker paddle wing fin flap leaf hinge visor shield guard start stop
    grate filter tray crisper bucket pail mop broom brush sponge towel rack hanger rod stopper
    plug cork spigot tap mixer showerhead water sink basin nob grip hilt tip point edge corner rim lip ledge
    flange skirt apron kickplate plinth pedestal platform tabletop worktop countertop island
    bar stool cabinetry drawerfront facade fascia bezel knob dome globe sphere cube block
    cylinder cone ring disc disk wheel tyre tire spoke hub cap hubcap pot pan skillet wok
    tong tongs pliers clamp vise vice saw drill hammer wrench spanner ruler scale balance
    oven door display window thing object item stuff lamp shade shades fixture unit appliance
    machine device gadget system mechanism assembly link joint one""".split()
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


def is_word(tok: str) -> bool:
    """A token that can name something: letters, or a name joined by underscores ("link_1",
    "left_door_joint", as URDF links and joints are named)."""
    return tok.isalpha() or ("_" in tok and tok[0].isalpha() and tok.replace("_", "").isalnum())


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
_tag(ENDPOINT_PHRASES.first_words() | LOW_END_PHRASES.first_words() | POSE_PHRASES.first_words() | VAGUE_PHRASES.first_words() | HALF_WORDS.first_words(), AMT)
_tag(NEG_WORDS | NEG_PHRASES.first_words(), NEG)
_tag(("few", "several", "once", "twice", "thrice"), AMT)
_tag(REL_PRE.first_words() | REL_POST.first_words() | ABS_PRE.first_words() | HEDGES, MARK)
_tag(PRO_ONE | OTHER_WORDS, PRON)
_tag((",", ".", ";", "!", "?", ":", "#", "'s", "'t"), PUNCT)
for _p in list(PARTICIPLES):
    if TAGS.get(_p, ATTR) != ATTR or _p in STATE_ATTRIBUTES:  # "closed" is a state, "hit" a verb
        del PARTICIPLES[_p]
_tag(PARTICIPLES, PARTICIPLE)

VOCAB = (
    set(VERBS) | set(PARTICIPLES) | NOUNS | set(MODIFIERS) | ATTRIBUTES | STATE_ATTRIBUTES | set(ORDINALS)
    | set(CARDINALS) | set(FRACTION_WORDS) | set(UNITS) | set(PARTICLES) | PERCENT_WORDS
    | RELATION_PHRASES.words() | ENDPOINT_PHRASES.words() | LOW_END_PHRASES.words() | POSE_PHRASES.words() | VAGUE_PHRASES.words() | SEQ_PHRASES.words()
    | FIRST_PHRASES.words() | CORRECTION_PHRASES.words() | FILLERS | set(QUANTS) | set(PRONOUNS) | OTHER_WORDS | SUPERLATIVE_PREFIX
    | POSITION_PHRASES.words() | FRAME_PHRASES.words() | REL_POST.words() | HALF_WORDS.words()
    | {"please", "halfway", "percent", "degrees", "clockwise", "counterclockwise", "anticlockwise"}
    | {"once", "twice", "thrice", "times", "time"}
    | {"number", "no", "nr", "num", "counting", "starting", "counted", "numbered", "end"} | TIME_WORDS
    | DIRECTION_PHRASES.words() | NEG_PHRASES.words() | CONJ_PHRASES.words() | FILLER_PHRASES.words()
    | SIMUL_PHRASES.words() | SUB_PHRASES.words() | ABS_PRE.words() | REL_PRE.words() | OF_WAY.words()
    | TURN_NOUNS.words() | MODIFIER_PHRASES.words() | NEG_WORDS | CONJ_WORDS | BEFORE_PHRASES.words()
)
PHRASE = 1048576  # PARTICIPLE is the next bit
"""Bit of words that only occur inside phrases ("way" in "all the way"): known, never corrected."""
for _w in VOCAB:
    if not TAGS.get(_w):
        TAGS[_w] = PHRASE
