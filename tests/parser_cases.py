"""Expected directive graphs for the table-driven parser tests (tests/test_parser_table.py).

A case is a command and its whole expected graph: every directive (in id order) and every relation.
``D`` describes an acted-on directive, ``L`` a reference-only landmark; a field left at its default
is still checked against that default (camera frame, stage 1, no modifiers, endpoint magnitude...).
Confidence is checked by band: "high" ≥ 0.9, "mid" in [0.5, 0.9), "low" < 0.5, "any".

``FREE_FORM`` are written one by one; ``TEMPLATED`` are generated from small tables (verbs × heads,
modifiers, units, numbers, ordinals, relations, politeness wrappers) whose expected graphs follow
from the table row.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from artlang_warp.config import DEFAULT_PARSER as P

__all__ = ["Case", "D", "L", "R", "FREE_FORM", "TEMPLATED", "ALL_CASES"]

_SI = {"deg": ("rad", math.pi / 180), "rad": ("rad", 1.0), "m": ("m", 1.0), "cm": ("m", 0.01),
       "mm": ("m", 0.001), "in": ("m", 0.0254), "turn": ("rad", 2 * math.pi),
       "ft": ("m", 0.3048), "min": ("s", 60.0), "s": ("s", 1.0),
       "C": ("degC", 1.0), "heat": ("deg", 1.0)}  # fmt: skip

END = ("endpoint", None, None)


def af(v: float) -> tuple:
    return ("absolute_fraction", v, "fraction")


def rf(v: float) -> tuple:
    return ("relative_fraction", v, "fraction")


def am(v: float, unit: str) -> tuple:
    u, k = _SI[unit]
    return ("absolute_metric", v * k, u)


def rm(v: float, unit: str) -> tuple:
    u, k = _SI[unit]
    return ("relative_metric", v * k, u)


@dataclass
class D:
    action: str | None
    head: str
    mods: tuple = ()
    ordinal: tuple | None = None
    direction: str | None = None
    mag: tuple = END
    frame: str = "camera"
    stage: int = 1
    act: bool = True
    plural: bool = False
    conf: str = "high"
    ref: int | None = None
    excl: tuple = ()
    attrs: tuple | None = None
    owner: str | None = None
    count: int | None = None
    sup: bool | None = None
    neg: bool | None = None
    vague: bool | None = None
    stride: int | None = None
    in_turn: str | None = None


def L(head: str, mods: tuple = (), **kw) -> D:
    return D(None, head, mods, act=False, **kw)


@dataclass
class R:
    source: int
    target: int
    relation: str


@dataclass
class Case:
    text: str
    directives: list[D]
    relations: list[R] = field(default_factory=list)
    topic: str = ""

    @property
    def id(self) -> str:
        return f"{self.topic}:{self.text}"


def _c(topic: str, rows: list[tuple]) -> list[Case]:
    out = []
    for row in rows:
        text, dirs = row[0], row[1]
        rels = row[2] if len(row) > 2 else []
        out.append(Case(text, dirs if isinstance(dirs, list) else [dirs], rels, topic))
    return out


LOW_VAGUE = "mid"  # vague amounts lower the confidence into the middle band

# ----------------------------------------------------------------------------------------------
# Free-form cases, one bullet of the issue at a time.

ACTIONS = _c("actions", [
    ("open the left door", D("open", "door", ("left",))),
    ("close the fridge door", D("close", "fridge door")),
    ("shut the oven door", D("close", "oven door")),
    ("pull out the second drawer from the top", D("open", "drawer", ordinal=(2, "top"), direction="out")),
    ("pull the drawer out", D("open", "drawer", direction="out")),
    ("push in the drawer", D("close", "drawer", direction="in")),
    ("push the drawer in", D("close", "drawer", direction="in")),
    ("push the drawer back in", D("close", "drawer", direction="in")),
    ("slide open the sliding door", D("open", "door", attrs=("sliding",))),
    ("slide the window shut", D("close", "window")),
    ("swing open the left door", D("open", "door", ("left",))),
    ("swing the door shut", D("close", "door")),
    ("lift the lid", D("open", "lid", direction="up")),
    ("lift the lid up", D("open", "lid", direction="up")),
    ("raise the toilet seat", D("open", "toilet seat", direction="up")),
    ("lower the lid", D("close", "lid", direction="down")),
    ("lower the lower lid", D("close", "lid", ("bottom",), direction="down")),
    ("pop open the lid", D("open", "lid")),
    ("pop the trunk open", D("open", "trunk")),
    ("crack open the window", D("open", "window", mag=af(P.vague_crack), conf=LOW_VAGUE, vague=True)),
    ("crack the window", D("open", "window", mag=af(P.vague_crack), conf=LOW_VAGUE)),
    ("leave the door ajar", D("open", "door", mag=af(P.vague_crack), conf=LOW_VAGUE)),
    ("fold the table leaf", D("close", "table leaf")),
    ("unfold the flap", D("open", "flap")),
    ("unfold the ironing board", D("open", "ironing board")),
    ("slam the door", D("close", "door")),
    ("pull the door closed", D("close", "door")),
    ("push the door open", D("open", "door")),
    ("shove the drawer shut", D("close", "drawer")),
    ("pull open the oven door", D("open", "oven door")),
    ("push the oven door closed", D("close", "oven door")),
    ("pull the drawer", D("open", "drawer", conf="mid")),
    ("push the door", D("close", "door", conf="mid")),
    ("leave the door open", D("open", "door")),
    ("keep the lid shut the whole time", D("close", "lid")),
    ("get the drawer open", D("open", "drawer")),
    ("make sure the freezer door is closed", D("close", "freezer door")),
    ("slide the door to the left", D("move", "door", direction="left")),
    ("slide the glass door right", D("move", "door", direction="right", attrs=("glass",))),
    ("slide the window up", D("move", "window", direction="up")),
    ("move the slider all the way to the right", D("move", "slider", direction="right")),
    ("move the slider 5 cm to the right", D("move", "slider", direction="right", mag=rm(5, "cm"))),
    ("slide the panel towards me", D("open", "panel", direction="out")),
    ("push it away from me", D("close", "part", direction="in", conf="mid")),
    ("flip up the lid", D("open", "lid", direction="up")),
    ("turn the knob", D("turn", "knob")),
    ("turn the left knob", D("turn", "knob", ("left",))),
    ("turn the knob to the right", D("turn", "knob", direction="right")),
    ("twist the knob counterclockwise", D("turn", "knob", direction="left")),
    ("twist the dial counter-clockwise", D("turn", "dial", direction="left")),
    ("rotate the knob 90 degrees clockwise", D("turn", "knob", direction="right", mag=rm(90, "deg"))),
    ("rotate the knob to 90 degrees", D("turn", "knob", mag=am(90, "deg"))),
    ("spin the wheel", D("turn", "wheel")),
    ("turn the faucet handle", D("turn", "faucet handle")),
    ("turn on the faucet", D("open", "faucet")),
    ("turn the tap off", D("close", "tap")),
    ("turn on the water", D("open", "water")),  # a noun, not a typo of "later"
    ("cover the pot", D("close", "pot")),  # "cover" the verb; "open the cover" the noun
    ("open the drawer instead of the door", [D("open", "drawer"), D("open", "door", act=False, neg=True)]),
    # A size said against another part is not read as a size; at least the other part is not the one
    ("open the door bigger than the left one", [D("open", "door"), D("open", "door", ("left",), act=False, neg=True)]),
    ("open the cover", D("open", "cover")),
    ("switch off the lamp", D("close", "lamp")),
    ("switch on the light", D("open", "light")),
    ("twist the cap open", D("open", "cap")),
    ("give the knob a quarter turn", D("turn", "knob", mag=rm(0.25, "turn"))),
    ("press the red button", D("press", "button", attrs=("red",))),
    ("press the power button", D("press", "power button")),
    ("push the button", D("press", "button")),
    ("flip the switch", D("press", "switch")),
    ("hit the start button", D("press", "start button")),
    ("press the stapler", D("press", "stapler")),
    ("push the second button from the left", D("press", "button", ordinal=(2, "left"))),
    ("yeet the drawer", D(None, "drawer", conf="low")),
    ("frobnicate the cabinet door open", D("open", "cabinet door", conf="low")),
    ("clean the oven door", D(None, "oven door", conf="low")),
    ("open the first and third drawers",
     [D("open", "drawer", ordinal=(1, "top", False)), D("open", "drawer", ordinal=(3, "top", False))]),
    ("open the first and the third drawer",
     [D("open", "drawer", ordinal=(1, "top", False)), D("open", "drawer", ordinal=(3, "top", False))]),
    ("open the drawer closest to the floor", D("open", "drawer", ("bottom",))),
    ("open the drawer nearest the ground", D("open", "drawer", ("bottom",))),
    ("open the door nearest to the ceiling", D("open", "door", ("top",))),
    ("turn the dial to zero", D("turn", "dial", mag=af(0.0))),
    ("set the knob to the minimum", D("move", "knob", mag=af(0.0))),
    ("turn the left knob to the lowest setting", D("turn", "knob", ("left",), mag=af(0.0))),
    ("set the left knob to high", D("move", "knob", ("left",))),
    ("turn the knob to its highest setting", D("turn", "knob")),
    ("set the screen at a 100 degree angle", D("move", "screen", mag=am(100, "deg"))),
    ("open the lid to a 45-degree angle", D("open", "lid", mag=am(45, "deg"))),
    ("open the door to an angle of 30 degrees", D("open", "door", mag=am(30, "deg"))),
    ("turn the knob to the 90 degree mark", D("turn", "knob", mag=am(90, "deg"))),
    ("open the drawer to a 10 cm opening", D("open", "drawer", mag=am(10, "cm"))),
    ("turn the dial three times", D("turn", "dial", mag=rm(3, "turn"))),
    ("rotate the knob 2 times to the left", D("turn", "knob", direction="left", mag=rm(2, "turn"))),
    ("spin the wheel twice", D("turn", "wheel", mag=rm(2, "turn"))),
    ("turn the knob once more", D("turn", "knob", mag=rm(1, "turn"))),
    ("press the button twice", D("press", "button")),
    ("step on the pedal to open the lid", [D("press", "pedal"), D("open", "lid")]),
    ("open the lid until it is upright", D("open", "lid", mag=("absolute_metric", None, None))),
    ("set the screen upright", D("move", "screen", mag=("absolute_metric", None, None))),
    ("raise the lid into the upright position", D("open", "lid", direction="up", mag=("absolute_metric", None, None))),
    ("open the upright freezer", D("open", "freezer", attrs=("upright",))),
    ("fold the blade out", D("open", "blade", direction="out")),
    ("fold out the leaf", D("open", "leaf", direction="out")),
    ("push the screen back", D("move", "screen", direction="in")),
    ("push the toilet seat back", D("move", "toilet seat", direction="in")),
    ("push the drawer back", D("close", "drawer", direction="in")),
    ("push in the lid", D("close", "lid", direction="in")),
    ("push the screen forward", D("move", "screen", direction="out")),
    ("fling the door open", D("open", "door")),
    ("prop the door open", D("open", "door")),
    ("bang the door shut", D("close", "door")),
    ("open the door slowly over 3 seconds", D("open", "door")),
    ("open the door in 2 seconds", D("open", "door")),
    ("open the doors at either end", D("open", "door", ("outer",), plural=True, sup=True)),
    ("open the doors on both sides", D("open", "door", ("outer",), plural=True, sup=True)),
    ("open the door at the very end", D("open", "door", ("outer",), sup=True)),
    ("open the door at the right end", D("open", "door", ("right",))),
    ("open the rest of the drawers", D("open", "drawer", plural=True)),
    ("open the top drawer, then the rest of the drawers",
     [D("open", "drawer", ("top",)), D("open", "drawer", plural=True, stage=2, excl=(0,))]),
    ("open the fridge left door", D("open", "door", ("left",), owner="fridge")),
    ("open the dresser top drawer", D("open", "drawer", ("top",), owner="dresser")),
    ("open the drawer under the desk top", [D("open", "drawer"), L("desk top")], [R(0, 1, "below")]),
    ("open the left door the rest of the way", D("open", "door", ("left",))),
    ("finish opening the drawer", D("open", "drawer")),
    ("close whatever is open", D("close", "part", plural=True, attrs=("open",), conf="mid")),
    ("open drawers 2 through 4", [D("open", "drawer", ordinal=(2, "top", False)), D("open", "drawer", ordinal=(3, "top", False)),
                                  D("open", "drawer", ordinal=(4, "top", False))]),
    ("close doors one to two", [D("close", "door", ordinal=(1, "left", False)), D("close", "door", ordinal=(2, "left", False))]),
    ("open drawer 2 to 30%", D("open", "drawer", ordinal=(2, "top", False), mag=af(0.3))),
    ("close the door most of the way", D("close", "door", mag=af(1 - P.vague_mostly), conf=LOW_VAGUE, vague=True)),
    ("close the door almost all the way", D("close", "door", mag=af(1 - P.vague_nearly), conf=LOW_VAGUE, vague=True)),
    ("close the door partway", D("close", "door", mag=af(1 - P.vague_partial), conf=LOW_VAGUE, vague=True)),
    ("close the door a little", D("close", "door", mag=rf(P.vague_little), conf=LOW_VAGUE, vague=True)),
    ("have the left drawer pulled out", D("open", "drawer", ("left",), direction="out")),
    ("i want the lid lifted", D("open", "lid", direction="up")),
    ("get the knob turned to the left", D("turn", "knob", direction="left")),
    ("i need the drawer pushed in", D("close", "drawer", direction="in")),
    ("have the knob rotated 90 degrees", D("turn", "knob", mag=rm(90, "deg"))),
    ("after the drawer is pulled out, open the door", [D("open", "drawer", direction="out"), D("open", "door", stage=2)]),
    ("use the handle to open the left door", [D("open", "door", ("left",)), L("handle")], [R(0, 1, "attached_to")]),
    ("put the pot on the low shelf", [D("open", "pot"), L("shelf", ("bottom",))], [R(0, 1, "attached_to")]),
    ("open the left door using the handle", [D("open", "door", ("left",)), L("handle")], [R(0, 1, "attached_to")]),
    ("use the left knob to turn it on", D("open", "knob", ("left",))),
    ("open the drawer with a handle", [D("open", "drawer"), L("handle")], [R(0, 1, "attached_to")]),
    ("open the door with a push", D("open", "door")),
    ("close the drawer with a quick shove", D("close", "drawer")),
    ("open the drawer that has a handle", [D("open", "drawer"), L("handle")], [R(0, 1, "attached_to")]),
    ("open the doors that have handles", [D("open", "door", plural=True), L("handle", plural=True)],
     [R(0, 1, "attached_to")]),
    ("pull the door handles", [D("open", "handle", plural=True, conf="mid"), L("door", plural=True)],
     [R(0, 1, "attached_to")]),
    ("use the left knob to turn it 90 degrees", D("turn", "knob", ("left",), mag=rm(90, "deg"))),
    ("open the top row of drawers", D("open", "drawer", ("top",), plural=True)),
    ("open the drawers in the left column", D("open", "drawer", ("left",), plural=True)),
    ("close the bottom row", D("close", "part", ("bottom",), plural=True, conf="mid")),
    ("open the drawer by a third", D("open", "drawer", mag=rf(1 / 3))),
    ("open the drawer by a little", D("open", "drawer", mag=rf(P.vague_little), conf=LOW_VAGUE, vague=True)),
    ("open the drawer a little more", D("open", "drawer", mag=rf(P.vague_little), conf=LOW_VAGUE, vague=True)),
    ("take the lid off the pot", [D("open", "lid"), L("pot")], [R(0, 1, "attached_to")]),
    ("put the lid on", D("close", "lid")),
    ("put the lid back on the pot", [D("close", "lid"), L("pot")], [R(0, 1, "attached_to")]),
    ("put the light on", D("open", "light")),
    ("light the burner", D("open", "burner")),  # to light: to switch on
    # "Front" after a noun that ends the phrase is a piece of it, not a second part.
    # A time is a setting only for a timer, and no joint is marked in one; elsewhere a duration is skipped.
    ("set the timer knob to 2 minutes", D("move", "timer knob", mag=am(2, "min"))),
    ("set the timer for 5 minutes", D("move", "timer", mag=am(5, "min"))),
    ("turn the timer to 30 seconds", D("turn", "timer", mag=am(30, "s"))),
    ("hold the door open for 5 seconds", D("open", "door")),
    # A temperature is a setting no joint is marked in: with its scale ("°C", "degrees Fahrenheit", "400F",
    # converted to °C), or degrees of heat on an unsaid scale where a heating verb or a cooker's setting
    # says so; the degrees of a knob, of an opening verb or of a step stay an angle.
    ("set the oven to 180 °C", D("move", "oven", mag=am(180, "C"))),
    ("set the oven to 180°C", D("move", "oven", mag=am(180, "C"))),
    ("turn the oven to 200 degrees celsius", D("turn", "oven", mag=am(200, "C"))),
    ("heat the oven to 392 F", D("move", "oven", mag=am(200, "C"))),
    ("set the left knob to 356 degrees fahrenheit", D("move", "knob", ("left",), mag=am(180, "C"))),
    ("set the oven to 180 degrees", D("move", "oven", mag=am(180, "heat"))),
    ("preheat the oven to 350", D("turn", "oven", mag=am(350, "heat"), conf="low")),
    ("set the temperature to 200", D("move", "temperature", mag=am(200, "heat"))),
    ("lower the temperature to 150 degrees", D("close", "temperature", direction="down", mag=am(150, "heat"))),
    ("raise the temperature by 20 degrees", D("open", "temperature", direction="up", mag=rm(20, "heat"))),
    ("set the fridge to 4 degrees", D("move", "fridge", mag=am(4, "heat"))),
    ("turn the knob to 180 degrees", D("turn", "knob", mag=am(180, "deg"))),
    ("open the oven 90 degrees", D("open", "oven", mag=am(90, "deg"))),
    ("turn the oven by 90 degrees", D("turn", "oven", mag=rm(90, "deg"))),
    ("move the oven 30 degrees", D("move", "oven", mag=rm(30, "deg"))),
    # A control set to a name ("cotton", "defrost", "the grill setting") is a setting, not a part.
    ("turn the dial to cotton", D("turn", "dial", mag=("absolute_metric", None, None))),
    ("set the washer to the delicates program", D("move", "washer", mag=("absolute_metric", None, None))),
    ("set the microwave to defrost", D("move", "microwave", mag=("absolute_metric", None, None))),
    ("turn the knob to the grill setting", D("turn", "knob", mag=("absolute_metric", None, None))),
    ("turn the dial to the drawer", [D("turn", "dial"), L("drawer")], [R(0, 1, "attached_to")]),
    ("pull the drawer front", D("open", "drawer front", conf="mid")),  # "pull" alone: open, less sure
    ("open the top drawer front", D("open", "drawer front", ("top",))),
    ("close the drawer fronts", D("close", "drawer front", plural=True)),
    ("open the drawer in front", D("open", "drawer", ("front",))),
    ("ignite the left burner", D("open", "burner", ("left",))),
    ("turn the light off", D("close", "light")),
    ("pull the handle on the door", [D("open", "handle", conf="mid"), L("door")], [R(0, 1, "attached_to")]),
])

MAGNITUDES = _c("magnitudes", [
    ("open the door", D("open", "door")),
    ("close the door", D("close", "door")),
    ("open the door fully", D("open", "door")),
    ("open the door all the way", D("open", "door")),
    ("completely close the drawer", D("close", "drawer")),
    ("open the right door 10 degrees further than the left door",
     [D("open", "door", ("right",), mag=rm(10, "deg")), L("door", ("left",))], [R(0, 1, "matches")]),
    ("open the right door a bit less than the left one",
     [D("open", "door", ("right",), mag=rf(-P.vague_little), conf="any", vague=True), L("door", ("left",))],
     [R(0, 1, "matches")]),
    ("open the door as far as it goes", D("open", "door")),
    ("open the door wide", D("open", "door")),
    ("turn the knob to the max", D("turn", "knob")),
    ("open the fridge door halfway", D("open", "fridge door", mag=af(0.5))),
    ("half open the door", D("open", "door", mag=af(0.5))),
    ("open the door half open", D("open", "door", mag=af(0.5))),
    ("open the door to 30%", D("open", "door", mag=af(0.3))),
    ("open the door a quarter of the way", D("open", "door", mag=af(0.25))),
    ("open the door three quarters", D("open", "door", mag=af(0.75))),
    ("leave the lid three quarters open", D("open", "lid", mag=af(0.75))),
    ("open it 1/3 of the way", D("open", "part", mag=af(1 / 3), conf="mid")),
    ("open the drawer two thirds of the way", D("open", "drawer", mag=af(2 / 3))),
    ("open the lid ½ way", D("open", "lid", mag=af(0.5))),
    ("open the drawer ¾", D("open", "drawer", mag=af(0.75))),
    ("close the door halfway", D("close", "door", mag=af(0.5))),
    ("close the door three quarters of the way", D("close", "door", mag=af(0.25))),
    ("close the door to 30%", D("close", "door", mag=af(0.3))),
    ("open it halfway from where it is now", D("open", "part", mag=rf(0.5), conf="mid")),
    ("open the drawer 20% more", D("open", "drawer", mag=rf(0.2))),
    ("open the drawer 20% less", D("open", "drawer", mag=rf(-0.2))),
    ("open it another 10%", D("open", "part", mag=rf(0.1), conf="mid")),
    ("close it by 20%", D("close", "part", mag=rf(0.2), conf="mid")),
    ("open the door to 20 degrees", D("open", "door", mag=am(20, "deg"))),
    ("open the door 45°", D("open", "door", mag=am(45, "deg"))),
    ("open the door 90º", D("open", "door", mag=am(90, "deg"))),
    ("open the door twenty degrees", D("open", "door", mag=am(20, "deg"))),
    ("open the door forty-five degrees", D("open", "door", mag=am(45, "deg"))),
    ("slide the drawer to 10 cm", D("move", "drawer", mag=am(10, "cm"))),
    ("open the drawer 10 centimeters", D("open", "drawer", mag=am(10, "cm"))),
    ("open the drawer ten centimetres", D("open", "drawer", mag=am(10, "cm"))),
    ("open the drawer 100 millimetres", D("open", "drawer", mag=am(100, "mm"))),
    ("open the drawer 0.1 metres", D("open", "drawer", mag=am(0.1, "m"))),
    ("open the drawer 4 inches", D("open", "drawer", mag=am(4, "in"))),
    ("open the drawer 4 in", D("open", "drawer", mag=am(4, "in"))),
    ("open the drawer 2″", D("open", "drawer", mag=am(2, "in"))),
    ("open the drawer an inch", D("open", "drawer", mag=am(1, "in"))),
    ("crack the door open an inch", D("open", "door", mag=am(1, "in"))),
    ("pull the drawer out a foot", D("open", "drawer", direction="out", mag=am(1, "ft"))),
    ("open the drawer by a centimetre", D("open", "drawer", mag=rm(1, "cm"))),
    ("open the drawer an extra inch", D("open", "drawer", mag=rm(1, "in"))),
    ("turn the knob another degree", D("turn", "knob", mag=rm(1, "deg"))),
    ("open the door 1.5 radians", D("open", "door", mag=am(1.5, "rad"))),
    ("open the door pi/4", D("open", "door", mag=am(math.pi / 4, "rad"))),
    ("open the door to π/2 rad", D("open", "door", mag=am(math.pi / 2, "rad"))),
    ("turn the knob by 2pi", D("turn", "knob", mag=rm(2 * math.pi, "rad"))),
    ("rotate the dial 3*pi/4", D("turn", "dial", mag=rm(3 * math.pi / 4, "rad"))),
    ("open the door by pi / 6 more", D("open", "door", mag=rm(math.pi / 6, "rad"))),
    ("open the pipe", D("open", "pipe")),
    ("open it one and a half inches", D("open", "part", mag=am(1.5, "in"), conf="mid")),
    ("rotate the lid by 20°", D("turn", "lid", mag=rm(20, "deg"))),
    ("close the freezer door 20 degrees", D("close", "freezer door", mag=rm(20, "deg"))),
    ("open the drawer 5 cm more", D("open", "drawer", mag=rm(5, "cm"))),
    ("open the drawer another 15 degrees", D("open", "drawer", mag=rm(15, "deg"))),
    ("open the door by a further 10 degrees", D("open", "door", mag=rm(10, "deg"))),
    ("open the door an extra 5 cm", D("open", "door", mag=rm(5, "cm"))),
    ("close it 5 degrees", D("close", "part", mag=rm(5, "deg"), conf="mid")),
    ("open it 1 rad more", D("open", "part", mag=rm(1, "rad"), conf="mid")),
    ("turn the knob 45 degrees to the left", D("turn", "knob", direction="left", mag=rm(45, "deg"))),
    ("turn the knob a quarter turn", D("turn", "knob", mag=rm(0.25, "turn"))),
    ("rotate the dial one full turn", D("turn", "dial", mag=rm(1, "turn"))),
    ("spin the wheel two turns", D("turn", "wheel", mag=rm(2, "turn"))),
    ("turn the handle one and a half turns", D("turn", "handle", mag=rm(1.5, "turn"))),
    ("open the door to minus 10 degrees", D("open", "door", mag=am(-10, "deg"))),  # then out of range
    ("turn the middle knob to medium", D("turn", "knob", ("middle",), mag=af(0.5))),
    ("reset the drawer", D("move", "drawer", mag=("absolute_metric", None, None))),  # pose "rest"
    ("open the door no more than 30 degrees", D("open", "door", mag=am(30, "deg"), conf="any")),  # the bound
    ("open the door more than halfway", D("open", "door", mag=af(0.5 + 0.5 * P.vague_little), conf="any", vague=True)),
    ("open the drawer less than 10 cm", D("open", "drawer", mag=am(9, "cm"), conf="any", vague=True)),
    ("set the knob at medium heat", D("move", "knob", mag=af(0.5))),
    ("open the medium drawer", D("open", "medium drawer")),  # a size, not a setting
    # Settings after "on" are the amount, not "switch on"; "low" is on, just past the low end.
    ("put the burner on medium", D("move", "burner", mag=af(0.5))),
    ("leave the knob on the high setting", D("move", "knob")),
    ("put the knob on the medium setting", D("move", "knob", mag=af(0.5))),
    ("turn the knob to the medium setting", D("turn", "knob", mag=af(0.5))),
    ("put the left knob on low", D("move", "knob", ("left",), mag=af(P.setting_low))),
    ("switch the burner on low heat", D("open", "burner", mag=af(P.setting_low))),
    ("turn the burner to low", D("turn", "burner", mag=af(P.setting_low))),
    ("turn the stove on to medium", D("open", "stove", mag=af(0.5))),
    ("turn the knob negative 45 degrees", D("turn", "knob", mag=rm(-45, "deg"))),
    ("open the door pi over 4", D("open", "door", mag=am(45, "deg"))),
    ("open the door to pi over two", D("open", "door", mag=am(90, "deg"))),
    # A turn said after its count is the amount's unit, not a second order.
    ("turn the knob a half turn clockwise", D("turn", "knob", direction="right", mag=rm(0.5, "turn"))),
    ("give the right knob a half turn clockwise", D("turn", "knob", ("right",), direction="right",
                                                    mag=rm(0.5, "turn"))),
    ("turn the dial one full turn counterclockwise", D("turn", "dial", direction="left", mag=rm(1, "turn"))),
    ("rotate the knob 1 full turn to the right", D("turn", "knob", direction="right", mag=rm(1, "turn"))),
    ("open the door about 30 degrees", D("open", "door", mag=am(30, "deg"))),
    ("open the door to approximately 45°", D("open", "door", mag=am(45, "deg"))),
    ("open the door roughly halfway", D("open", "door", mag=af(0.5))),
    ("open the door to about 0.3", D("open", "door", mag=af(0.3), conf="mid")),
    ("open the door to 30", D("open", "door", mag=af(0.3), conf="mid")),
    ("open the lid slightly", D("open", "lid", mag=af(P.vague_slight), conf=LOW_VAGUE, vague=True)),
    ("open the door a crack", D("open", "door", mag=af(P.vague_crack), conf=LOW_VAGUE)),
    ("open the cupboard door just a bit", D("open", "cupboard door", mag=af(P.vague_slight), conf=LOW_VAGUE)),
    ("open the credenza flap a bit", D("open", "credenza flap", mag=af(P.vague_little), conf=LOW_VAGUE)),
    ("open the drawer a little", D("open", "drawer", mag=af(P.vague_little), conf=LOW_VAGUE)),
    ("open the drawer a little bit more", D("open", "drawer", mag=rf(P.vague_little), conf=LOW_VAGUE)),
    ("open the door a bit less", D("open", "door", mag=rf(-P.vague_little), conf=LOW_VAGUE)),
    ("open it a bit further", D("open", "part", mag=rf(P.vague_little), conf="low")),
    ("open the drawer more", D("open", "drawer", mag=rf(P.vague_little), conf=LOW_VAGUE)),
    ("close the drawer a bit", D("close", "drawer", mag=rf(P.vague_little), conf=LOW_VAGUE)),
    ("open the door partially", D("open", "door", mag=af(P.vague_partial), conf=LOW_VAGUE)),
    ("open the door most of the way", D("open", "door", mag=af(P.vague_mostly), conf=LOW_VAGUE)),
    ("open the door almost all the way", D("open", "door", mag=af(P.vague_nearly), conf=LOW_VAGUE)),
    ("open the door a lot more", D("open", "door", mag=rf(P.vague_lot), conf=LOW_VAGUE)),
    ("rotate the knob a few degrees", D("turn", "knob", mag=rm(P.vague_few, "deg"), conf=LOW_VAGUE)),
    ("open the drawer several centimetres", D("open", "drawer", mag=am(P.vague_several, "cm"), conf=LOW_VAGUE)),
    ("open the door 0 degrees", D("open", "door", mag=am(0, "deg"))),
    ("open the door -20 degrees", D("open", "door", mag=am(-20, "deg"))),
    ("open the door 720 degrees", D("open", "door", mag=am(720, "deg"))),
])

REFERRING = _c("referring", [
    ("open the freezer door", D("open", "freezer door")),
    ("open the cabinet drawer", D("open", "cabinet drawer")),
    ("open the washing machine door", D("open", "washing machine door")),
    ("open the trash can lid", D("open", "trash can lid")),
    ("open the laptop lid", D("open", "laptop lid")),
    ("open the credenza", D("open", "credenza")),
    ("open the doors", D("open", "door", plural=True)),
    ("open the shelves", D("open", "shelf", plural=True)),
    ("lower the blinds", D("close", "blind", direction="down", plural=True)),
    ("open the top left drawer", D("open", "drawer", ("top", "left"))),
    ("open the upper-left door", D("open", "door", ("top", "left"))),
    ("open the bottom right cabinet door", D("open", "cabinet door", ("bottom", "right"))),
    ("open the lower drawer", D("open", "drawer", ("bottom",))),
    ("open the middle drawer", D("open", "drawer", ("middle",))),
    ("open the centre drawer", D("open", "drawer", ("middle",))),
    ("open the center drawer", D("open", "drawer", ("middle",))),
    ("open the inner door", D("open", "door", ("inner",))),
    ("open the outer door", D("open", "door", ("outer",))),
    ("open the rear door", D("open", "door", ("back",))),
    ("open the front door", D("open", "door", ("front",))),
    ("open the leftmost door", D("open", "door", ("left",), sup=True)),
    ("open the far left door", D("open", "door", ("left",), sup=True)),
    ("open the bottom-most drawer", D("open", "drawer", ("bottom",), sup=True)),
    ("open the highest drawer", D("open", "drawer", ("top",), sup=True)),
    ("open the lowest shelf", D("open", "shelf", ("bottom",), sup=True)),
    ("open the outermost drawer", D("open", "drawer", ("outer",), sup=True)),
    ("open the top drawer", D("open", "drawer", ("top",), sup=False)),
    ("open the left-hand door", D("open", "door", ("left",))),
    ("open the right hand side door", D("open", "door", ("right",))),
    ("open the door on the left", D("open", "door", ("left",))),
    ("open the door on the right-hand side", D("open", "door", ("right",))),
    ("open the drawer at the top", D("open", "drawer", ("top",))),
    ("pull out the drawer on the bottom right", D("open", "drawer", ("bottom", "right"), direction="out")),
    ("open the door in the top left corner", D("open", "door", ("top", "left"))),
    ("open the drawer at the top-right", D("open", "drawer", ("top", "right"))),
    ("open the drawer in the middle", D("open", "drawer", ("middle",))),
    ("open the door at the very bottom", D("open", "door", ("bottom",), sup=True)),
    ("open the door furthest to the left", D("open", "door", ("left",), sup=True)),
    ("open the upper cabinet door on the right", D("open", "cabinet door", ("top", "right"))),
    ("open the second drawer from the top", D("open", "drawer", ordinal=(2, "top", True))),
    ("open the third door from the left", D("open", "door", ordinal=(3, "left", True))),
    ("open the third from the left", D("open", "part", ordinal=(3, "left"), conf="mid")),
    ("open the second drawer counting from the bottom", D("open", "drawer", ordinal=(2, "bottom"))),
    ("open the third drawer down", D("open", "drawer", ordinal=(3, "top"))),
    ("open the second shelf up", D("open", "shelf", ordinal=(2, "bottom"))),
    ("open the 2nd drawer", D("open", "drawer", ordinal=(2, "top", False))),
    ("open the first door", D("open", "door", ordinal=(1, "left", False))),
    ("open the last drawer", D("open", "drawer", ordinal=(1, "bottom"))),
    ("open the last door", D("open", "door", ordinal=(1, "right"))),
    ("open the second to last drawer", D("open", "drawer", ordinal=(2, "bottom"))),
    ("open the penultimate door", D("open", "door", ordinal=(2, "right"))),
    ("open drawer 2", D("open", "drawer", ordinal=(2, "top", False))),
    ("open door 1", D("open", "door", ordinal=(1, "left", False))),
    ("open door number 3", D("open", "door", ordinal=(3, "left"))),
    ("open door #2", D("open", "door", ordinal=(2, "left"))),
    ("press button 3", D("press", "button", ordinal=(3, "left"))),
    ("open drawer two", D("open", "drawer", ordinal=(2, "top"))),
    ("open drawer 2 halfway", D("open", "drawer", ordinal=(2, "top"), mag=af(0.5))),
    ("close the first two drawers", D("close", "drawer", ordinal=(1, "top"), plural=True, count=2)),
    ("open the small glass door", D("open", "door", attrs=("small", "glass"))),
    ("open the round wooden lid", D("open", "lid", attrs=("round", "wooden"))),
    ("open the large white fridge door", D("open", "fridge door", attrs=("large", "white"))),
    ("open the small left glass door", D("open", "door", ("left",), attrs=("small", "glass"))),
    ("close the open drawer", D("close", "drawer", attrs=("open",))),
    ("open the closed door", D("open", "door", attrs=("closed",))),
    ("open the glass", D("open", "glass")),
    ("open the light wood door", D("open", "door", attrs=("light", "wood"))),
    ("open the cabinet's left door", D("open", "door", ("left",), frame="object", owner="cabinet")),
    ("open the fridge's left door", D("open", "door", ("left",), frame="object", owner="fridge")),
    ("turn the oven's temperature knob clockwise by 90°",
     D("turn", "temperature knob", direction="right", mag=rm(90, "deg"), frame="object", owner="oven")),
    ("open the door of the microwave", D("open", "door", owner="microwave")),
    ("open the lid of the trash can", D("open", "lid", owner="trash can")),
    ("open the top of the box", D("open", "top", owner="box")),
    ("open the top flap of the box", D("open", "flap", ("top",), owner="box")),
    ("open the right one", D("open", "part", ("right",), conf="mid")),
    ("open the top", D("open", "top", ("top",))),
    ("open the left", D("open", "part", ("left",), conf="mid")),
])

FRAMES = _c("frames", [
    ("open the door on my left", D("open", "door", ("left",), frame="user")),
    ("open my left door", D("open", "door", ("left",), frame="user")),
    ("open the door to my right", D("open", "door", ("right",), frame="user")),
    ("open the left door from my perspective", D("open", "door", ("left",), frame="user")),
    ("from my point of view, open the right drawer", D("open", "drawer", ("right",), frame="user")),
    ("open the left door as i see it", D("open", "door", ("left",), frame="user")),
    ("open its left door", D("open", "door", ("left",), frame="object")),
    ("open the door on its right", D("open", "door", ("right",), frame="object")),
    ("open the left door from the fridge's point of view", D("open", "door", ("left",), frame="object")),
    ("open the left door from its own perspective", D("open", "door", ("left",), frame="object")),
    ("open the door on your left", D("open", "door", ("left",), frame="camera")),
    ("open the left door as seen from the front", D("open", "door", ("left",), frame="camera")),
    ("slide the door 5 cm to my left", D("move", "door", direction="left", frame="user", mag=rm(5, "cm"))),
])

RELATIONS = _c("relations", [
    ("open the drawer below the left door", [D("open", "drawer"), L("door", ("left",))], [R(0, 1, "below")]),
    ("open the drawer under the sink", [D("open", "drawer"), L("sink")], [R(0, 1, "below")]),
    ("open the drawer beneath the oven", [D("open", "drawer"), L("oven")], [R(0, 1, "below")]),
    ("open the door underneath the counter", [D("open", "door"), L("counter")], [R(0, 1, "below")]),
    ("open the drawer above the oven door", [D("open", "drawer"), L("oven door")], [R(0, 1, "above")]),
    ("open the door on top of the drawer", [D("open", "door"), L("drawer")], [R(0, 1, "above")]),
    ("open the cabinet over the sink", [D("open", "cabinet"), L("sink")], [R(0, 1, "above")]),
    ("open the cabinet to the left of the fridge", [D("open", "cabinet"), L("fridge")], [R(0, 1, "left_of")]),
    ("open the door left of the drawer", [D("open", "door"), L("drawer")], [R(0, 1, "left_of")]),
    ("open the door right of the drawer", [D("open", "door"), L("drawer")], [R(0, 1, "right_of")]),
    ("open the door to the right of the oven", [D("open", "door"), L("oven")], [R(0, 1, "right_of")]),
    ("open the door next to the fridge", [D("open", "door"), L("fridge")], [R(0, 1, "next_to")]),
    ("open the drawer beside the oven", [D("open", "drawer"), L("oven")], [R(0, 1, "next_to")]),
    ("open the drawer closest to the oven", [D("open", "drawer"), L("oven")], [R(0, 1, "next_to")]),
    ("open the door nearest the window", [D("open", "door"), L("window")], [R(0, 1, "next_to")]),
    ("open the drawer near the sink", [D("open", "drawer"), L("sink")], [R(0, 1, "next_to")]),
    ("open the door in front of the drawer", [D("open", "door"), L("drawer")], [R(0, 1, "in_front_of")]),
    ("open the drawer behind the door", [D("open", "drawer"), L("door")], [R(0, 1, "behind")]),
    ("open the drawer between the two doors", [D("open", "drawer"), L("door"), L("door", excl=(1,))],
     [R(0, 1, "between"), R(0, 2, "between")]),
    ("open the drawer between the left door and the right door",
     [D("open", "drawer"), L("door", ("left",)), L("door", ("right",))], [R(0, 1, "between"), R(0, 2, "between")]),
    ("open the drawer between the left and right doors",
     [D("open", "drawer"), L("door", ("left",)), L("door", ("right",))], [R(0, 1, "between"), R(0, 2, "between")]),
    ("pull the handle on the left door", [D("open", "handle", conf="mid"), L("door", ("left",))],
     [R(0, 1, "attached_to")]),
    ("open the handle attached to the freezer door", [D("open", "handle"), L("freezer door")],
     [R(0, 1, "attached_to")]),
    ("open the shelf in the fridge", [D("open", "shelf"), L("fridge")], [R(0, 1, "attached_to")]),
    ("press the button on the microwave", [D("press", "button"), L("microwave")], [R(0, 1, "attached_to")]),
    ("open the handle of the left door", [D("open", "handle"), L("door", ("left",))], [R(0, 1, "attached_to")]),
    # A component compound: the side words and the ordinal before it name the host part.
    ("open the middle door handle", [D("open", "handle"), L("door", ("middle",))], [R(0, 1, "attached_to")]),
    ("pull the second drawer handle from the top",
     [D("open", "handle", conf="mid"), L("drawer", ordinal=(2, "top"))], [R(0, 1, "attached_to")]),
    ("open the top drawer handle on the left",
     [D("open", "handle", ("left",)), L("drawer", ("top",))], [R(0, 1, "attached_to")]),
    ("turn the left burner knob", D("turn", "burner knob", ("left",))),
    ("open the left door with the round knob", [D("open", "door", ("left",)), L("knob", attrs=("round",))],
     [R(0, 1, "attached_to")]),
    ("open the left door's handle", [D("open", "handle", frame="object"), L("door", ("left",))],
     [R(0, 1, "attached_to")]),
    ("open the drawer below the left door and the top drawer",
     [D("open", "drawer"), L("door", ("left",)), D("open", "drawer", ("top",))], [R(0, 1, "below")]),
    ("open the drawer below the door next to the fridge", [D("open", "drawer"), L("door"), L("fridge")],
     [R(0, 1, "below"), R(1, 2, "next_to")]),
    ("open the top drawer and the one below it",
     [D("open", "drawer", ("top",)), D("open", "drawer"), L("drawer", ("top",), ref=0)], [R(1, 2, "below")]),
    ("open the drawer next to the top one", [D("open", "drawer"), L("drawer", ("top",))], [R(0, 1, "next_to")]),
    ("open the drawer directly below the microwave", [D("open", "drawer"), L("microwave")], [R(0, 1, "below")]),
    ("open the door immediately to the left of the drawer", [D("open", "door"), L("drawer")], [R(0, 1, "left_of")]),
    # A step from the part said last: on the side said, else away from where that one was placed.
    ("open the top drawer, then the next one",
     [D("open", "drawer", ("top",)), D("open", "drawer", stage=2), L("drawer", ("top",), ref=0, stage=2)],
     [R(1, 2, "below")]),
    ("open the top drawer then the next",
     [D("open", "drawer", ("top",)), D("open", "drawer", stage=2), L("drawer", ("top",), ref=0, stage=2)],
     [R(1, 2, "below")]),
    ("open the bottom drawer and the next one up",
     [D("open", "drawer", ("bottom",)), D("open", "drawer"), L("drawer", ("bottom",), ref=0)], [R(1, 2, "above")]),
    ("open the second drawer and the one after it",
     [D("open", "drawer", ordinal=(2, "top", False)), D("open", "drawer"),
      L("drawer", ordinal=(2, "top", False), ref=0)], [R(1, 2, "below")]),
    ("open the third drawer, then the previous one",
     [D("open", "drawer", ordinal=(3, "top", False)), D("open", "drawer", stage=2),
      L("drawer", ordinal=(3, "top", False), ref=0, stage=2)], [R(1, 2, "above")]),
    ("open the right door and the next one over",
     [D("open", "door", ("right",)), D("open", "door"), L("door", ("right",), ref=0)], [R(1, 2, "left_of")]),
    ("open the left door, then the one to its right",
     [D("open", "door", ("left",)), D("open", "door", stage=2), L("door", ("left",), ref=0, stage=2)],
     [R(1, 2, "right_of")]),
    ("open the top drawer, then the next drawer down",
     [D("open", "drawer", ("top",)), D("open", "drawer", stage=2), L("drawer", ("top",), ref=0, stage=2)],
     [R(1, 2, "below")]),
    ("open the one to its right", D("open", "part", ("right",), frame="object", conf="any")),
    ("open the door on the cabinet's left", D("open", "door", ("left",), frame="object", owner="cabinet")),
    ("open the door on the cabinet's right side", D("open", "door", ("right",), frame="object", owner="cabinet")),
])

STAGES = _c("stages", [
    ("open the left door and the top drawer", [D("open", "door", ("left",)), D("open", "drawer", ("top",))]),
    ("open the fridge and the freezer", [D("open", "fridge"), D("open", "freezer")]),
    ("open the door and close the drawer", [D("open", "door"), D("close", "drawer")]),
    ("open the door and lower the lid", [D("open", "door"), D("close", "lid", direction="down")]),
    ("open the left door, then close the drawer", [D("open", "door", ("left",)), D("close", "drawer", stage=2)]),
    ("open the left door then close the drawer", [D("open", "door", ("left",)), D("close", "drawer", stage=2)]),
    ("open the door and then close the drawer", [D("open", "door"), D("close", "drawer", stage=2)]),
    ("open the door, after that close the drawer", [D("open", "door"), D("close", "drawer", stage=2)]),
    ("open the door. afterwards, close the drawer", [D("open", "door"), D("close", "drawer", stage=2)]),
    ("open the door. Then close the drawer.", [D("open", "door"), D("close", "drawer", stage=2)]),
    ("open the door; close the drawer", [D("open", "door"), D("close", "drawer", stage=2)]),
    ("open the door, close the drawer", [D("open", "door"), D("close", "drawer", stage=2)]),
    ("first open the door, then close the drawer", [D("open", "door"), D("close", "drawer", stage=2)]),
    ("first open the oven, then the microwave, and finally press the button",
     [D("open", "oven"), D("open", "microwave", stage=2), D("press", "button", stage=3)]),
    ("open the door first, then the drawer", [D("open", "door"), D("open", "drawer", stage=2)]),
    ("open the door but first close the drawer", [D("open", "door", stage=2), D("close", "drawer")]),
    ("open the door, but first, close the drawer", [D("open", "door", stage=2), D("close", "drawer")]),
    ("open the door. But first, close the drawer", [D("open", "door", stage=2), D("close", "drawer")]),
    ("open the door but before that close the drawer", [D("open", "door", stage=2), D("close", "drawer")]),
    ("close the drawer and first open the door", [D("close", "drawer", stage=2), D("open", "door")]),
    ("open the door then close it but first close the drawer",
     [D("open", "door", stage=2), D("close", "door", stage=3, ref=0), D("close", "drawer")]),
    ("open the door, then the drawer", [D("open", "door"), D("open", "drawer", stage=2)]),
    ("close the drawer after opening the door", [D("close", "drawer", stage=2), D("open", "door")]),
    ("before opening the door, close the drawer", [D("open", "door", stage=2), D("close", "drawer")]),
    ("after you open the door, close the drawer", [D("open", "door"), D("close", "drawer", stage=2)]),
    ("close the drawer before you open the door", [D("close", "drawer"), D("open", "door", stage=2)]),
    ("open the door after the drawer is closed", [D("open", "door", stage=2), D("close", "drawer")]),
    ("open the door once the drawer is shut", [D("open", "door", stage=2), D("close", "drawer")]),
    ("open the door before the drawer is closed", [D("open", "door"), D("close", "drawer", stage=2)]),
    ("close the door while the drawer is open", [D("close", "door"), D("open", "drawer")]),
    ("open the door and the drawer at the same time", [D("open", "door"), D("open", "drawer")]),
    ("open the door while pulling out the drawer", [D("open", "door"), D("open", "drawer", direction="out")]),
    ("open the door, then the drawer, then the lid",
     [D("open", "door"), D("open", "drawer", stage=2), D("open", "lid", stage=3)]),
    ("open the door close the drawer", [D("open", "door"), D("close", "drawer")]),
    ("open the left door and the top drawer halfway",
     [D("open", "door", ("left",), mag=af(0.5)), D("open", "drawer", ("top",), mag=af(0.5))]),
    ("open the left door halfway and the drawer", [D("open", "door", ("left",), mag=af(0.5)), D("open", "drawer")]),
    ("open the door halfway and the drawer a quarter of the way",
     [D("open", "door", mag=af(0.5)), D("open", "drawer", mag=af(0.25))]),
    ("halfway open the door and the drawer", [D("open", "door", mag=af(0.5)), D("open", "drawer", mag=af(0.5))]),
    ("pull out the drawer and the tray", [D("open", "drawer", direction="out"), D("open", "tray", direction="out")]),
    ("slide the left door and the right door to the left",
     [D("move", "door", ("left",), direction="left"), D("move", "door", ("right",), direction="left")]),
    ("leave the door open and the drawer closed", [D("open", "door"), D("close", "drawer")]),
    ("open the left and right doors", [D("open", "door", ("left",)), D("open", "door", ("right",))]),
    ("open the top, middle and bottom drawers",
     [D("open", "drawer", ("top",)), D("open", "drawer", ("middle",)), D("open", "drawer", ("bottom",))]),
    ("open the door, the drawer and the lid", [D("open", "door"), D("open", "drawer"), D("open", "lid")]),
    ("open the left or the right door",
     [D("open", "door", ("left",), conf="mid"), D("open", "door", ("right",), conf="mid")]),
])

ANAPHORA = _c("anaphora", [
    ("open the door and then close it", [D("open", "door"), D("close", "door", stage=2, ref=0)]),
    ("first open the door then close it", [D("open", "door"), D("close", "door", stage=2, ref=0)]),
    ("open the left drawer and close it again",
     [D("open", "drawer", ("left",)), D("close", "drawer", ("left",), stage=2, ref=0)]),
    ("open the left door and the drawer, then close them",
     [D("open", "door", ("left",)), D("open", "drawer"), D("close", "door", ("left",), stage=2, ref=0),
      D("close", "drawer", stage=2, ref=1)]),
    ("open both doors, then close them", [D("open", "door", plural=True, count=2),
                                          D("close", "door", plural=True, count=2, stage=2, ref=0)]),
    ("open the door, close it, then open it again",
     [D("open", "door"), D("close", "door", stage=2, ref=0), D("open", "door", stage=3, ref=0)]),
    ("pull the drawer out push it in",
     [D("open", "drawer", direction="out"), D("close", "drawer", direction="in", stage=2, ref=0)]),
    ("open the door and the drawer and close them",
     [D("open", "door"), D("open", "drawer"), D("close", "door", stage=2, ref=0), D("close", "drawer", stage=2, ref=1)]),
    ("open the fridge door, then close", [D("open", "fridge door"), D("close", "fridge door", stage=2, ref=0)]),
    ("open the second drawer from the top and then shut that one",
     [D("open", "drawer", ordinal=(2, "top")), D("close", "drawer", ordinal=(2, "top"), stage=2, ref=0)]),
    ("open the left door, then the other one", [D("open", "door", ("left",)), D("open", "door", stage=2, excl=(0,))]),
    ("open the left door and close the other door", [D("open", "door", ("left",)), D("close", "door", excl=(0,))]),
    ("open one door and then the other", [D("open", "door", count=1), D("open", "door", stage=2, excl=(0,))]),
    ("open the top drawer, then the others", [D("open", "drawer", ("top",)),
                                              D("open", "drawer", stage=2, excl=(0,), plural=True)]),
    ("open the drawer and then the one next to it",
     [D("open", "drawer"), D("open", "drawer", stage=2), L("drawer", stage=2, ref=0)], [R(1, 2, "next_to")]),
    ("open it", D("open", "part", conf="mid")),
    ("close", D("close", "part", conf="mid")),
    ("open the drawer beside it", [D("open", "drawer"), L("part", conf="mid")], [R(0, 1, "next_to")]),
])

PLURALS = _c("plurals", [
    ("open all drawers", D("open", "drawer", plural=True)),
    ("open all the drawers", D("open", "drawer", plural=True)),
    ("open all of the cabinet doors", D("open", "cabinet door", plural=True)),
    ("open every door", D("open", "door", plural=True)),
    ("open each drawer", D("open", "drawer", plural=True)),
    ("open both doors", D("open", "door", plural=True, count=2)),
    ("close both of the doors", D("close", "door", plural=True, count=2)),
    # "each" after a plural's amount is each one's; "clockwise" on an opening verb is the way it swings;
    # a bare number after a named part is an amount, not an index.
    ("open the doors to 45 degrees each", D("open", "door", plural=True, mag=am(45, "deg"))),
    ("open the left door 45 degrees clockwise", D("open", "door", ("left",), mag=am(45, "deg"))),
    ("open the right door 30 degrees counterclockwise", D("open", "door", ("right",), mag=am(30, "deg"))),
    ("open the left door 45", D("open", "door", ("left",), mag=("absolute_fraction", 0.45, "fraction"), conf="mid")),
    ("open door two", D("open", "door", ordinal=(2, "left"))),
    # With no verb, an amount sets the part to it; a part named alone before an order on "it" is its topic.
    ("left door 30°", D("move", "door", ("left",), mag=am(30, "deg"))),
    ("the drawer 10 cm", D("move", "drawer", mag=am(10, "cm"))),
    ("left door: 30 degrees", D("move", "door", ("left",), mag=am(30, "deg"))),
    ("the drawer, open it", D("open", "drawer")),
    ("the left door, close it and then open the drawer", [D("close", "door", ("left",)), D("open", "drawer", stage=2)]),
    # A condition on the order's own part narrows it to parts in that state ("unless it is open": closed).
    ("close the drawer if it is open", D("close", "drawer", attrs=("open",))),
    ("if the drawer is open, close it", D("close", "drawer", attrs=("open",))),
    ("open the left door unless it is already open", D("open", "door", ("left",), attrs=("closed",))),
    ("close the drawers if they aren't closed", D("close", "drawer", plural=True, attrs=("open",))),
    # "If it isn't already", "unless it already is", "if needed" add nothing to the order.
    ("open the drawer if it isn't already open", D("open", "drawer", attrs=("closed",))),
    ("open the drawer fully if it isn't already", D("open", "drawer")),
    ("close the doors if they aren't already", D("close", "door", plural=True)),
    ("open the left door if needed", D("open", "door", ("left",))),
    # "Leave X (as it is / alone)" with nothing to do is not an order, and a plural before leaves X out;
    # "without touching X" leaves X out; ", just / but the Y" after a negated object is the order.
    ("close everything but leave the drawer as it is", [D("close", "part", plural=True, excl=(1,)),
                                                        D(None, "drawer", act=False, neg=True, conf="low")]),
    ("close the right door and leave the rest", [D("close", "door", ("right",)),
                                                 D(None, "door", act=False, neg=True, plural=True, excl=(0,), conf="low")]),
    ("leave the drawer alone", D(None, "drawer", act=False, neg=True, conf="low")),
    ("close the doors without touching the drawer", [D("close", "door", plural=True, excl=(1,)),
                                                     D("close", "drawer", act=False, neg=True)]),
    ("don't close the left door, just the right one", [D("close", "door", ("left",), act=False, neg=True),
                                                       D("close", "door", ("right",))]),
    ("don't open the drawer but the door", [D("open", "drawer", act=False, neg=True), D("open", "door")]),
    # A bare number for a further step takes the unit said before ("and then 30 more": degrees).
    ("open the left door 30 degrees and then 30 more",
     [D("open", "door", ("left",), mag=am(30, "deg")), D("open", "door", ("left",), mag=rm(30, "deg"), stage=2, ref=0)]),
    ("open the drawer 10 cm, then another 5",
     [D("open", "drawer", mag=am(10, "cm")), D("open", "drawer", mag=rm(5, "cm"), stage=2, ref=0)]),
    ("open the left door perpendicular", D("open", "door", ("left",), mag=am(90, "deg"))),
    ("turn the glasses's right leg to 30 degrees", D("turn", "leg", ("right",), frame="object", owner="glasses",
                                                     mag=am(30, "deg"))),
    # "Thing", "something" name no kind ("the thing on the left" is "the one on the left"); "that opens"
    # says nothing more of "everything".
    ("open the thing on the left", D("open", "part", ("left",), conf="mid")),
    ("close all the things", D("close", "part", plural=True)),
    ("open something", D("open", "part", conf="mid")),
    ("open everything that opens", D("open", "part", plural=True)),
    ("open everything which can be opened", D("open", "part", plural=True)),
    # "The same amount" is the amount said last; "the same angle as" a matched position.
    ("open the left door halfway and the right door the same amount",
     [D("open", "door", ("left",), mag=af(0.5)), D("open", "door", ("right",), mag=af(0.5))]),
    ("open the left door 30 degrees, then open the right door by the same amount",
     [D("open", "door", ("left",), mag=am(30, "deg")), D("open", "door", ("right",), mag=rm(30, "deg"), stage=2)]),
    ("open the right door the same angle as the left one",
     [D("open", "door", ("right",), mag=("absolute_metric", None, None)), L("door", ("left",))], [R(0, 1, "matches")]),
    # "until it stops", "till the end", "until it won't go further": the open end.
    ("open the drawer till the end", D("open", "drawer")),
    ("open the drawer until it won't go further", D("open", "drawer")),
    ("pull the drawer until it can't", D("open", "drawer", conf="mid")),
    # A count said of a set is that many of it: "one of the drawers" is a drawer, not all of them.
    ("open one of the drawers", D("open", "drawer", count=1)),
    ("open any one of the drawers", D("open", "drawer", count=1)),
    ("open two of the doors", D("open", "door", plural=True, count=2)),
    ("close all three drawers", D("close", "drawer", plural=True, count=3)),
    ("open the two top drawers", D("open", "drawer", ("top",), plural=True, count=2)),
    ("close the top two drawers", D("close", "drawer", ("top",), plural=True, count=2)),
    ("open 2 drawers", D("open", "drawer", plural=True, count=2)),
    ("close the drawers", D("close", "drawer", plural=True)),
    ("open these doors", D("open", "door", plural=True)),
    ("open all doors halfway", D("open", "door", plural=True, mag=af(0.5))),
    ("open the left door but not the right one",
     [D("open", "door", ("left",)), D("open", "door", ("right",), act=False, neg=True)]),
    ("open all drawers except the top one",
     [D("open", "drawer", plural=True, excl=(1,)), D("open", "drawer", ("top",), act=False, neg=True)]),
    ("open all doors but the left one",
     [D("open", "door", plural=True, excl=(1,)), D("open", "door", ("left",), act=False, neg=True)]),
    ("open all the doors but one",
     [D("open", "door", plural=True, excl=(1,)), D("open", "door", act=False, neg=True, count=1)]),
    ("open every drawer except for two of them",
     [D("open", "drawer", plural=True, excl=(1,)), D("open", "drawer", act=False, neg=True, plural=True, count=2)]),
    ("open all but one door",
     [D("open", "door", plural=True, excl=(1,)), D("open", "door", act=False, neg=True, count=1)]),
    ("close all but two drawers",
     [D("close", "drawer", plural=True, excl=(1,)), D("close", "drawer", act=False, neg=True, plural=True, count=2)]),
    ("open every other drawer", D("open", "drawer", plural=True, stride=2)),
    ("open every other drawer from the bottom", D("open", "drawer", plural=True, stride=2)),  # stride_from: bottom
    ("open alternate drawers", D("open", "drawer", plural=True, stride=2)),
    ("close every second door", D("close", "door", plural=True, stride=2)),
    ("open every third drawer halfway", D("open", "drawer", plural=True, stride=3, mag=af(0.5))),
    ("open every other drawer in the left column", D("open", "drawer", ("left",), plural=True, stride=2)),
    ("open every drawer other than the top one",
     [D("open", "drawer", plural=True, excl=(1,)), D("open", "drawer", ("top",), act=False, neg=True)]),
    ("open the drawers one by one", D("open", "drawer", plural=True, in_turn="reading")),
    ("close the doors from left to right", D("close", "door", plural=True, in_turn="left")),
    ("open the drawers in turn", D("open", "drawer", plural=True, in_turn="reading")),
    ("open the drawers one at a time from the bottom", D("open", "drawer", plural=True, in_turn="bottom")),
    ("open the drawers from the bottom one by one", D("open", "drawer", plural=True, in_turn="bottom")),
    ("close the doors in turn from the right", D("close", "door", plural=True, in_turn="right")),
    ("open the second drawer from the bottom one by one", D("open", "drawer", ordinal=(2, "bottom"))),
    ("open the drawers, one at a time", D("open", "drawer", plural=True, in_turn="reading")),
    ("open all drawers, starting with the bottom one", D("open", "drawer", plural=True, in_turn="bottom")),
    ("close the drawers from the top down", D("close", "drawer", plural=True, in_turn="top")),
    ("open the doors, then close them one after another",
     [D("open", "door", plural=True), D("close", "door", plural=True, stage=2, ref=0, in_turn="reading")]),
    ("open the third drawer from the bottom up", D("open", "drawer", ordinal=(3, "bottom", True))),
    ("open everything except the left door and the right door",
     [D("open", "part", plural=True, excl=(1, 2)), D("open", "door", ("left",), act=False, neg=True),
      D("open", "door", ("right",), act=False, neg=True)]),
    ("close all drawers but the top one and the bottom one",
     [D("close", "drawer", plural=True, excl=(1, 2)), D("close", "drawer", ("top",), act=False, neg=True),
      D("close", "drawer", ("bottom",), act=False, neg=True)]),
    ("open all the doors except the glass door and the pantry door",
     [D("open", "door", plural=True, excl=(1, 2)), D("open", "door", attrs=("glass",), act=False, neg=True),
      D("open", "pantry door", act=False, neg=True)]),
    ("open all doors except the left one and the top drawer",
     [D("open", "door", plural=True, excl=(1,)), D("open", "door", ("left",), act=False, neg=True),
      D("open", "drawer", ("top",))]),
    ("open the two", [D("open", "part", plural=True, count=2, conf="mid")]),
    ("close all three", [D("close", "part", plural=True, count=3)]),
    ("open all drawers except the bottom two",
     [D("open", "drawer", plural=True, excl=(1,)),
      D("open", "drawer", ("bottom",), plural=True, count=2, act=False, neg=True)]),
    ("open the drawers but the top one stays shut",
     [D("open", "drawer", plural=True, excl=(1,)), D("open", "drawer", ("top",), act=False, neg=True)]),
    ("open everything but the drawers",
     [D("open", "part", plural=True, excl=(1,)), D("open", "drawer", plural=True, act=False, neg=True)]),
    ("open both doors but the drawer too",
     [D("open", "door", plural=True), D("open", "drawer")]),
    ("don't open the drawer", D("open", "drawer", act=False, neg=True)),
    ("do not close the fridge", D("close", "fridge", act=False, neg=True)),
])

CORRECTIONS = _c("corrections", [
    ("open the left door, no, the right door", D("open", "door", ("right",))),
    ("open the left door, I mean the right door", D("open", "door", ("right",))),
    ("open the left door, or rather the right one", D("open", "door", ("right",))),
    ("open the left door. No, the right one.", D("open", "door", ("right",))),
    ("open the top drawer, sorry, the bottom one", D("open", "drawer", ("bottom",))),
    ("close the drawer - no, the door", D("close", "door")),
    ("open the left door 45 degrees, no, the right one", D("open", "door", ("right",), mag=am(45, "deg"))),
    ("open the left door 45 degrees, wait, make that 60", D("open", "door", ("left",), mag=am(60, "deg"))),
    ("open the door to 30 degrees, actually 60", D("open", "door", mag=am(60, "deg"))),
    ("open the drawer by 10 cm, no, 15", D("open", "drawer", mag=rm(15, "cm"))),
    ("open the door, no, close it", D("close", "door")),
    ("open the door and the drawer, no wait, just the drawer", D("open", "drawer")),
    ("open the left door, no wait, the right one, then close the drawer",
     [D("open", "door", ("right",)), D("close", "drawer", stage=2)]),
    ("No, open the right door", D("open", "door", ("right",))),
    ("open the door, wait 2 seconds, then close it", [D("open", "door"), D("close", "door", stage=2, ref=0)]),
    # "wait" with an order after "then" / "and" is a pause; with a part or an amount it takes back.
    ("open the door, wait, then close it", [D("open", "door"), D("close", "door", stage=2, ref=0)]),
    ("open the door, then wait, and then close it", [D("open", "door"), D("close", "door", stage=2, ref=0)]),
    ("open the left door, wait, the right door", D("open", "door", ("right",))),
    ("open it all the way", D("open", "part", conf="mid")),
    ("close them all the way", D("close", "part", plural=True, conf="mid")),
])

ROBUSTNESS = _c("robustness", [
    ("OPEN THE LEFT DOOR!!!", D("open", "door", ("left",))),
    ("Open The Left Door.", D("open", "door", ("left",))),
    ("open the left door, please.", D("open", "door", ("left",))),
    ("  open   the  left   door  ", D("open", "door", ("left",))),
    ("could you please open the left door", D("open", "door", ("left",))),
    ("would you kindly close the fridge", D("close", "fridge")),
    ("I want you to open the drawer", D("open", "drawer")),
    ("I'd like the door open", D("open", "door")),
    ("can you get the drawer open for me?", D("open", "drawer")),
    ("please make sure the freezer door is closed", D("close", "freezer door")),
    ("hey robot, can you crack the window open a bit?", D("open", "window", mag=af(P.vague_little), conf=LOW_VAGUE)),
    ("computer, open the door", D("open", "door")),
    ("go ahead and open the oven", D("open", "oven")),
    ("let's open the fridge", D("open", "fridge")),
    ("open the door gently and slowly", D("open", "door")),
    ("quickly shut the oven", D("close", "oven")),
    ("open the door now please, thanks", D("open", "door")),
    ("opne the left door", D("open", "door", ("left",))),
    ("clsoe the drawr", D("close", "drawer", conf="mid")),
    ("oepn teh door", D("open", "door", conf="mid")),
    ("open the lfet door", D("open", "door", ("left",), conf="high")),
    ("close the lft door", D("close", "door", ("left",), conf="any")),
    ("open the btm drawer", D("open", "drawer", ("bottom",), conf="any")),
    ("open the drawer halfay", D("open", "drawer", mag=af(0.5))),
    ("pleese open the cabnet", D("open", "cabinet", conf="mid")),
    ("open the tabel drawer", D("open", "table drawer")),
    ("rotate the knob 90 degres", D("turn", "knob", mag=rm(90, "deg"))),
    ("trun the knbo", D("turn", "knob", conf="mid")),
    # A common English word is what was meant, unless a letter was left out or two swapped.
    ("cook the food", D(None, "food", conf="low")),  # not "look the fold"
    ("bake a cake", D(None, "cake", conf="low")),
    ("open the drawer with the spoons", [D("open", "drawer"), L("spoon", plural=True)], [R(0, 1, "attached_to")]),
    ("lose the door", D("close", "door", conf="any")),  # "close", a letter left out
    ("open the smal drawr", D("open", "drawer", attrs=("small",), conf="mid")),
    ("pull out the botom drwer", D("open", "drawer", ("bottom",), direction="out", conf="mid")),
    ("open link 3", D("open", "link", ordinal=(3, "left"))),
    ("open link_3", D("open", "link_3")),  # a name, as the URDF spells it
    ("set joint_0 to 30 degrees", D("move", "joint_0", mag=am(30, "deg"))),
    ("open left_door and right_door", [D("open", "left_door"), D("open", "right_door")]),
    ("open the oven", D("open", "oven")),
    ("open the café door", D("open", "cafe door")),
    ("open the ｄｏｏｒ", D("open", "door")),
    ("open the door ”now”", D("open", "door")),
    ("Öffne the door", D(None, "door", conf="low")),
    ("open the door 😀", D("open", "door")),
    ("open the drawer below the left door!?", [D("open", "drawer"), L("door", ("left",))], [R(0, 1, "below")]),
    ("the left door", D(None, "door", ("left",), conf="low")),
    ("left door open", D("open", "door", ("left",))),
    ("drawer 2 closed", D("close", "drawer", ordinal=(2, "top"))),
    ("open it by 900%", D("open", "part", mag=rf(9.0), conf="mid")),
    ("open the door to 500 degrees", D("open", "door", mag=am(500, "deg"))),
    ("close the drawer by 3 metres", D("close", "drawer", mag=rm(3, "m"))),
    ("open the door -50%", D("open", "door", mag=af(-0.5))),
])

GENERAL = _c("general", [
    ("Please open the bottom drawer of the nightstand halfway.",
     D("open", "drawer", ("bottom",), mag=af(0.5), owner="nightstand")),
    ("Can you close all the cabinet doors?", D("close", "cabinet door", plural=True)),
    ("Rotate the faucet handle 45 degrees counterclockwise.", D("turn", "faucet handle", direction="left",
                                                                 mag=rm(45, "deg"))),
    ("Open the refrigerator's freezer compartment.", D("open", "freezer compartment", frame="object",
                                                        owner="refrigerator")),
    ("Set the oven door to 30 degrees.", D("move", "oven door", mag=am(30, "deg"))),
    ("Set the drawer to half open.", D("open", "drawer", mag=af(0.5))),
    ("Move the left door to 50%.", D("move", "door", ("left",), mag=af(0.5))),
    ("Open door 3 and drawer 1.", [D("open", "door", ordinal=(3, "left")), D("open", "drawer", ordinal=(1, "top"))]),
    ("Open drawers 1 and 2", [D("open", "drawer", ordinal=(1, "top")), D("open", "drawer", ordinal=(2, "top"))]),
    ("open the 3rd and 4th drawers",
     [D("open", "drawer", ordinal=(3, "top")), D("open", "drawer", ordinal=(4, "top"))]),
    ("Close the door that is open.", D("close", "door", attrs=("open",))),
    ("close the open one", D("close", "part", attrs=("open",), conf="mid")),
    ("close whichever door is open", D("close", "door", attrs=("open",))),
    ("open whatever drawers are closed", D("open", "drawer", attrs=("closed",), plural=True)),
    ("close the door that is open and open the closed one",
     [D("close", "door", attrs=("open",)), D("open", "door", attrs=("closed",))]),
    ("swing the left door wide open", D("open", "door", ("left",))),
    ("tilt the screen back a bit", D("move", "screen", direction="in", mag=rf(P.vague_little), conf="mid", vague=True)),
    ("tilt the screen forward by 20 degrees", D("move", "screen", direction="out", mag=rm(20, "deg"))),
    ("push the drawer back", D("close", "drawer", direction="in")),
    ("open the left door to a right angle", D("open", "door", ("left",), mag=am(90, "deg"))),
    ("open the left door by a right angle", D("open", "door", ("left",), mag=rm(90, "deg"))),
    ("turn the dial by a full rotation", D("turn", "dial", mag=rm(1, "turn"))),
    ("pull the drawer out 5 more cm", D("open", "drawer", direction="out", mag=rm(5, "cm"))),
    ("open the door ten more degrees", D("open", "door", mag=rm(10, "deg"))),
    ("take the lid off", D("open", "lid")),
    ("start the dishwasher", D("open", "dishwasher")),
    ("open the drawer second from the top", D("open", "drawer", ordinal=(2, "top", True))),
    ("open the door third from the left", D("open", "door", ordinal=(3, "left", True))),
    ("open the next-to-last drawer", D("open", "drawer", ordinal=(2, "bottom", False))),
    ("open the next to last door", D("open", "door", ordinal=(2, "right", False))),
    ("open the door which isn't the right one", [D("open", "door", excl=(1,)), D("open", "door", ("right",), act=False, neg=True)]),
    ("close the drawer that isn't closed", D("close", "drawer", attrs=("open",))),
    ("open the door that is not open", D("open", "door", attrs=("closed",))),
    ("open the door that is not the left one", [D("open", "door", excl=(1,)), D("open", "door", ("left",), act=False, neg=True)]),
    ("open the door that isn't on the left", [D("open", "door", excl=(1,)), D("open", "door", ("left",), act=False, neg=True)]),
    ("open the doors that are not on the left",
     [D("open", "door", plural=True, excl=(1,)), D("open", "door", ("left",), plural=True, act=False, neg=True)]),
    ("open the drawers not on the left",
     [D("open", "drawer", plural=True, excl=(1,)), D("open", "drawer", ("left",), plural=True, act=False, neg=True)]),
    ("close every drawer not at the top",
     [D("close", "drawer", plural=True, excl=(1,)), D("close", "drawer", ("top",), plural=True, act=False, neg=True)]),
    ("press the stop button", D("press", "stop button")),
    ("pry the cover off", D("open", "cover")),
    ("take out the drawer", D("move", "drawer", direction="out")),
    ("open the right door as far as the left one", [D("open", "door", ("right",), mag=("absolute_metric", None, None)), L("door", ("left",))],
     [R(0, 1, "matches")]),
    ("open the middle door to the same angle as the left door",
     [D("open", "door", ("middle",), mag=("absolute_metric", None, None)), L("door", ("left",))], [R(0, 1, "matches")]),
    ("open the bottom drawer like the top one", [D("open", "drawer", ("bottom",), mag=("absolute_metric", None, None)), L("drawer", ("top",))],
     [R(0, 1, "matches")]),
    ("set the right knob to match the left knob", [D("move", "knob", ("right",), mag=("absolute_metric", None, None)), L("knob", ("left",))],
     [R(0, 1, "matches")]),
    ("open the left door twice as far as the right one",
     [D("open", "door", ("left",), mag=af(2.0)), L("door", ("right",))], [R(0, 1, "matches")]),  # pose "matched"
    ("open the drawer half as far as the top one", [D("open", "drawer", mag=af(0.5)), L("drawer", ("top",))],
     [R(0, 1, "matches")]),
    ("open the lid three times as wide as the left one",
     [D("open", "lid", mag=af(3.0)), L("lid", ("left",))], [R(0, 1, "matches")]),
    ("open the door as far as it goes", D("open", "door")),
    ("open the lid as wide as possible", D("open", "lid")),
    ("open the door farthest from the drawers", [D("open", "door"), L("drawer", plural=True)], [R(0, 1, "far_from")]),
    ("open the drawer furthest away from the sink", [D("open", "drawer"), L("sink")], [R(0, 1, "far_from")]),
    ("Open the drawer that's below the sink", [D("open", "drawer"), L("sink")], [R(0, 1, "below")]),
    ("Open the door which is on the left", D("open", "door", ("left",))),
    ("Open up the cupboard", D("open", "cupboard")),
    ("Open the left and the right door halfway.",
     [D("open", "door", ("left",), mag=af(0.5)), D("open", "door", ("right",), mag=af(0.5))]),
    ("Open both the top and bottom drawers.", [D("open", "drawer", ("top",)), D("open", "drawer", ("bottom",))]),
    ("Open the doors on the left side.", D("open", "door", ("left",), plural=True)),
    ("Open everything.", D("open", "part", plural=True)),
    ("Close all.", D("close", "part", plural=True)),
    ("Open the one on the right.", D("open", "part", ("right",), conf="mid")),
    ("Shut it.", D("close", "part", conf="mid")),
    ("Pop the hood", D("open", "hood", conf="mid")),
    ("Open the car's trunk", D("open", "trunk", frame="object", owner="car")),
    ("Lift the stapler arm", D("open", "stapler arm", direction="up")),
    ("Fold the glasses", D("close", "glasses")),
    ("Unfold the left temple of the glasses", D("open", "temple", ("left",), owner="glasses")),
    ("Press the pedal of the trash can", D("press", "pedal", owner="trash can")),
    ("open the left door 45 degrees and the right door 90 degrees",
     [D("open", "door", ("left",), mag=am(45, "deg")), D("open", "door", ("right",), mag=am(90, "deg"))]),
    ("open the door to 45 degrees, then to 90 degrees",
     [D("open", "door", mag=am(45, "deg")), D("open", "door", mag=am(90, "deg"), stage=2, ref=0)]),
    ("open the microwave, wait 5 seconds, then close it",
     [D("open", "microwave"), D("close", "microwave", stage=2, ref=0)]),
    ("slide the door left, then the panel", [D("move", "door", direction="left"),
                                             D("move", "panel", direction="left", stage=2)]),
    ("leave the door open, then the drawer", [D("open", "door"), D("open", "drawer", stage=2)]),
    ("open the door. thanks", D("open", "door")),
    ("open the armoire's upper hatch slightly", D("open", "hatch", ("top",), frame="object", owner="armoire",
                                                   mag=af(P.vague_slight), conf=LOW_VAGUE)),
    ("tilt the monitor down a bit", D("move", "monitor", direction="down", mag=rf(P.vague_little), conf=LOW_VAGUE)),
    ("retract the keyboard tray", D("close", "keyboard tray")),
    ("extend the drawer slide", D("open", "drawer slide")),
    ("swing the gate open to the left", D("open", "gate", direction="left")),
    ("Open the left door of the fridge by 30 degrees and then pull out the bottom drawer",
     [D("open", "door", ("left",), owner="fridge", mag=rm(30, "deg")),
      D("open", "drawer", ("bottom",), direction="out", stage=2)]),
    ("i need the microwave door open about halfway", D("open", "microwave door", mag=af(0.5))),
    ("could you swing the right cabinet door open to 90 degrees?",
     D("open", "cabinet door", ("right",), mag=am(90, "deg"))),
    ("pull the top drawer out 10 cm, then push it back in",
     [D("open", "drawer", ("top",), direction="out", mag=am(10, "cm")),
      D("close", "drawer", ("top",), direction="in", stage=2, ref=0)]),
    ("rotate the stove knob on the far right to 180 degrees",
     D("turn", "stove knob", ("right",), sup=True, mag=am(180, "deg"))),
    ("close every drawer on the right", D("close", "drawer", ("right",), plural=True)),
    ("open the two doors of the wardrobe", D("open", "door", owner="wardrobe", plural=True, count=2)),
    ("turn the left burner knob a bit to the left",
     D("turn", "burner knob", ("left",), direction="left", mag=rf(P.vague_little), conf=LOW_VAGUE)),
    ("open the oven door all the way, then close it halfway",
     [D("open", "oven door"), D("close", "oven door", mag=af(0.5), stage=2, ref=0)]),
    ("open all the doors except the freezer door",
     [D("open", "door", plural=True, excl=(1,)), D("open", "freezer door", act=False, neg=True)]),
    ("open the glass door but leave the wooden one closed",
     [D("open", "door", attrs=("glass",)), D("close", "door", attrs=("wooden",))]),
    ("raise the laptop screen to 110 degrees", D("open", "laptop screen", direction="up", mag=am(110, "deg"))),
    ("push the drawer all the way in", D("close", "drawer", direction="in")),
    ("pull the drawer all the way out", D("open", "drawer", direction="out")),
    ("open the 2 left drawers", D("open", "drawer", ("left",), plural=True, count=2)),
    ("open the second and third drawers from the top",
     [D("open", "drawer", ordinal=(2, "top", True)), D("open", "drawer", ordinal=(3, "top", True))]),
    ("open the drawers on the left, then the ones on the right",
     [D("open", "drawer", ("left",), plural=True), D("open", "drawer", ("right",), plural=True, stage=2)]),
    ("open the door to the balcony", [D("open", "door"), L("balcony")], [R(0, 1, "attached_to")]),
    ("move the slider to the end", D("move", "slider")),
    ("open and close the door", [D("open", "door"), D("close", "door", stage=2, ref=0)]),
    ("lift and rotate the lid", [D("open", "lid", direction="up"), D("turn", "lid", stage=2, ref=0)]),
    ("open the door halfway then fully", [D("open", "door", mag=af(0.5)), D("open", "door", stage=2, ref=0)]),
    ("hold the door open", D("open", "door")),
    ("lock the door", D(None, "door", conf="low")),
    ("grab the handle and pull it out", D("open", "handle", direction="out")),
    ("grab the handle", D(None, "handle", conf="low")),
    ("grasp the top handle and pull", D("open", "handle", ("top",), conf="mid")),
    ("take hold of the top handle, then pull it", D("open", "handle", ("top",), conf="mid")),
    ("hold the knob and turn it 90 degrees", D("turn", "knob", mag=rm(90, "deg"))),
    ("grab the handles and pull them", D("open", "handle", plural=True, conf="mid")),
    ("grab the top handle and pull the door open", [D("open", "door"), L("handle", ("top",))],
     [R(0, 1, "attached_to")]),
    ("hold the door open and pull the drawer", [D("open", "door"), D("open", "drawer", conf="mid")]),
    ("flush the toilet", D(None, "toilet", conf="low")),
    ("swing the door on the left shut and open the door on my right",
     [D("close", "door", ("left",)), D("open", "door", ("right",), frame="user")]),
    ("i'd like you to shut the lower right drawer", D("close", "drawer", ("bottom", "right"))),
    ("push the drawer in a quarter of the way", D("close", "drawer", direction="in", mag=af(0.75))),
    ("open the topmost and bottommost drawers",
     [D("open", "drawer", ("top",), sup=True), D("open", "drawer", ("bottom",), sup=True)]),
])

FREE_FORM: list[Case] = (
    GENERAL + ACTIONS + MAGNITUDES + REFERRING + FRAMES + RELATIONS + STAGES + ANAPHORA + PLURALS + ROBUSTNESS
    + CORRECTIONS
)

# ----------------------------------------------------------------------------------------------
# Templated cases.

_HEADS = ["door", "drawer", "freezer door", "oven door", "cabinet drawer", "lid"]
_PARAPHRASES = [  # (verb phrase with {h} for "the <head>", action, direction)
    ("open {h}", "open", None), ("close {h}", "close", None), ("shut {h}", "close", None),
    ("pull out {h}", "open", "out"), ("push in {h}", "close", "in"), ("slide open {h}", "open", None),
    ("swing open {h}", "open", None), ("pop open {h}", "open", None), ("pull {h} open", "open", None),
    ("push {h} shut", "close", None), ("swing {h} closed", "close", None), ("unfold {h}", "open", None),
    ("get {h} open", "open", None), ("leave {h} closed", "close", None),
]  # fmt: skip
_MODS = [("left", "left", False), ("right", "right", False), ("top", "top", False), ("bottom", "bottom", False),
         ("upper", "top", False), ("lower", "bottom", False), ("front", "front", False), ("back", "back", False),
         ("rear", "back", False), ("middle", "middle", False), ("centre", "middle", False),
         ("center", "middle", False), ("inner", "inner", False), ("outer", "outer", False),
         ("leftmost", "left", True), ("rightmost", "right", True), ("topmost", "top", True),
         ("uppermost", "top", True), ("bottommost", "bottom", True), ("innermost", "inner", True)]  # fmt: skip
_ANGLE_UNITS = [("degrees", "deg"), ("deg", "deg"), ("°", "deg"), ("degree", "deg"), ("rad", "rad"),
                ("radians", "rad")]  # fmt: skip
_LENGTH_UNITS = [("cm", "cm"), ("centimetres", "cm"), ("centimeters", "cm"), ("mm", "mm"), ("millimetres", "mm"),
                 ("millimeters", "mm"), ("m", "m"), ("metres", "m"), ("meters", "m"), ("inches", "in"),
                 ("in", "in"), ("″", "in")]  # fmt: skip
_NUMBER_WORDS = [("five", 5), ("ten", 10), ("twenty", 20), ("thirty five", 35), ("forty-five", 45), ("sixty", 60),
                 ("ninety", 90), ("a hundred", 100), ("one hundred and twenty", 120), ("zero point five", 0.5),
                 ("one and a half", 1.5), ("two and a half", 2.5)]  # fmt: skip
_FRACTIONS = [("halfway", 0.5), ("half way", 0.5), ("a quarter of the way", 0.25), ("three quarters of the way", 0.75),
              ("a third of the way", 1 / 3), ("two thirds of the way", 2 / 3), ("1/3 of the way", 1 / 3),
              ("to 30%", 0.3), ("to 75 percent", 0.75), ("30% of the way", 0.3), ("to 0.4", 0.4),
              ("one quarter of the way", 0.25), ("to 10 per cent", 0.1)]  # fmt: skip
_ORDINALS = [("first", 1), ("second", 2), ("third", 3), ("fourth", 4), ("5th", 5)]
_SIDES = ["top", "bottom", "left", "right"]
_RELATIONS = [("below", "below"), ("under", "below"), ("beneath", "below"), ("above", "above"), ("over", "above"),
              ("on top of", "above"), ("left of", "left_of"), ("to the left of", "left_of"),
              ("right of", "right_of"), ("to the right of", "right_of"), ("next to", "next_to"),
              ("beside", "next_to"), ("closest to", "next_to"), ("nearest to", "next_to"),
              ("in front of", "in_front_of"), ("behind", "behind"), ("attached to", "attached_to"),
              ("on", "attached_to"), ("diagonal from", "diagonal_to"), ("diagonally opposite", "diagonal_to"),
              ("diagonally across from", "diagonal_to"), ("catty-corner to", "diagonal_to"),
              ("kitty corner from", "diagonal_to")]  # fmt: skip
_POLITE = ["could you please {}", "please {}", "{} please", "can you {}?", "would you kindly {}",
           "I want you to {}", "{}, thanks", "Please, {}!", "kindly {}", "hey, {} for me"]  # fmt: skip
_POLITE_BASE = [("open the left door", D("open", "door", ("left",))),
                ("close the top drawer halfway", D("close", "drawer", ("top",), mag=af(0.5))),
                ("pull out the second drawer", D("open", "drawer", ordinal=(2, "top"), direction="out"))]  # fmt: skip


def _templated() -> list[Case]:
    out: list[Case] = []
    for verb, action, direction in _PARAPHRASES:
        for h in _HEADS[:4]:
            out.append(Case(verb.format(h=f"the {h}"), [D(action, h, direction=direction)], topic="t-actions"))
    for word, canon, sup in _MODS:
        for h in ("door", "drawer"):
            out.append(Case(f"open the {word} {h}", [D("open", h, (canon,), sup=sup)], topic="t-modifiers"))
    for word, unit in _ANGLE_UNITS:
        out.append(Case(f"open the door to 30 {word}", [D("open", "door", mag=am(30, unit))], topic="t-units"))
        out.append(Case(f"open the door by 15 {word}", [D("open", "door", mag=rm(15, unit))], topic="t-units"))
    for word, unit in _LENGTH_UNITS:
        out.append(Case(f"open the drawer to 4 {word}", [D("open", "drawer", mag=am(4, unit))], topic="t-units"))
        out.append(Case(f"open the drawer 2 {word} more", [D("open", "drawer", mag=rm(2, unit))], topic="t-units"))
    for word, v in _NUMBER_WORDS:
        out.append(Case(f"open the door {word} degrees", [D("open", "door", mag=am(v, "deg"))], topic="t-numbers"))
        out.append(Case(f"rotate the knob by {word} degrees", [D("turn", "knob", mag=rm(v, "deg"))], topic="t-numbers"))
    for phrase, v in _FRACTIONS:
        out.append(Case(f"open the drawer {phrase}", [D("open", "drawer", mag=af(v), conf="any")], topic="t-fractions"))
    for word, k in _ORDINALS:
        for side in _SIDES:
            out.append(Case(f"open the {word} drawer from the {side}", [D("open", "drawer", ordinal=(k, side, True))],
                            topic="t-ordinals"))
    for phrase, rel in _RELATIONS:
        out.append(Case(f"open the drawer {phrase} the left door", [D("open", "drawer"), L("door", ("left",))],
                        [R(0, 1, rel)], topic="t-relations"))
    for wrapper in _POLITE:
        for base, d in _POLITE_BASE:
            out.append(Case(wrapper.format(base), [d], topic="t-politeness"))
    for base, d in _POLITE_BASE:
        out.append(Case(base.upper(), [d], topic="t-case"))
        out.append(Case(base.title() + ".", [d], topic="t-case"))
    return out


TEMPLATED: list[Case] = _templated()
ALL_CASES: list[Case] = FREE_FORM + TEMPLATED
