"""The directive graph: what the typed parser hands to grounding (Sec. "Language-conditioned control graph").

A command becomes nodes d_i = (r_i, v_i, m_i, F_i, s_i, η_i) with a parser confidence c_i, and edges
(i, j, relation). Every closed set is a ``str`` enum whose values are exactly the strings of the JSON
form (``DirectiveGraph.to_json``), so ``Action.OPEN == "open"`` holds.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

__all__ = [
    "Action",
    "Direction",
    "MagnitudeType",
    "Frame",
    "Side",
    "RelationType",
    "Magnitude",
    "Ordinal",
    "Directive",
    "Relation",
    "DirectiveGraph",
    "GENERIC_HEAD",
    "UNIT_FRACTION",
    "UNIT_RAD",
    "UNIT_M",
]

GENERIC_HEAD = "part"
"""Head given to a referring expression that names no noun ("the left one", "it" with no antecedent)."""

UNIT_FRACTION = "fraction"
"""Unit of fraction magnitudes: a fraction of the joint's supported range (1.0 = the whole range)."""
UNIT_RAD = "rad"
"""Unit of angular metric magnitudes (radians)."""
UNIT_M = "m"
"""Unit of linear metric magnitudes (metres)."""


class Action(str, Enum):
    """Canonical action v_i. Paraphrases ("pull out", "shut", "pop open", ...) map onto these."""

    OPEN = "open"
    CLOSE = "close"
    TURN = "turn"
    """Rotate a knob, dial or continuous joint by or to an amount, without an open/closed reading."""
    PRESS = "press"
    """Press a button or switch."""
    MOVE = "move"
    """Move along a stated direction ("slide the door to the left") or to a stated amount; the grounder
    resolves the direction against each joint's displacement."""


class Direction(str, Enum):
    """Requested direction of motion, in the directive's frame (left/right) or the world (up/down),
    or along the part's own axis (in = towards its closed/housed side, out = towards the viewer)."""

    LEFT = "left"
    RIGHT = "right"
    UP = "up"
    DOWN = "down"
    IN = "in"
    OUT = "out"


class MagnitudeType(str, Enum):
    """The five target types of Eq. typed_target.

    With q_c the closed and q_o the open endpoint of the joint (for turn/move without an open/closed
    reading: the first and second observed states), q_now its current value, ``v`` the magnitude value,
    u = sign(q_o − q_c) and σ = +1 for an action towards open, −1 towards closed (for turn/move: the
    sense the stated direction resolves to):

    - ``endpoint``:           q* = q_o for open, q_c for close; ``value`` is None;
    - ``absolute_fraction``:  q* = q_c + v·(q_o − q_c). ``v`` is the target *openness*, for open and
      close alike: "open it halfway" → 0.5, "close it three quarters of the way" → 0.25;
    - ``relative_fraction``:  q* = q_now + σ·v·(q_o − q_c): "20% more" → 0.2, "a bit less" → −0.2;
    - ``absolute_metric``:    q* = q_c + u·v, ``v`` in rad or m measured from the closed endpoint:
      "open it to 20 degrees" → 0.349;
    - ``relative_metric``:    q* = q_now + σ·u·v: "by 5 cm", "another 15 degrees", "5 cm less" (v < 0).

    Absolute types are positions, relative types signed increments along the action. An amount with
    neither "to" nor "by"/"more" is read as a position for open ("open it 30 degrees") and as an
    increment for close, turn and move ("close it 10 degrees", "rotate the knob 90 degrees"), except
    fractions of the way, which are positions for close too ("close it halfway", and the vague "most
    of the way", "partway", "almost all the way"; "close it a little" stays a step).
    """

    ENDPOINT = "endpoint"
    ABSOLUTE_FRACTION = "absolute_fraction"
    RELATIVE_FRACTION = "relative_fraction"
    ABSOLUTE_METRIC = "absolute_metric"
    RELATIVE_METRIC = "relative_metric"


class Frame(str, Enum):
    """Frame F_i in which "left/right/front/back" are read."""

    CAMERA = "camera"
    """The viewer's, standing in front of the object and looking at it (the default)."""
    USER = "user"
    """The speaker's own ("my left", "on my right"), when they say so explicitly."""
    OBJECT = "object"
    """The object's own ("its left", "the fridge's left door"): the mirror image of the camera's."""


class Side(str, Enum):
    """The end an ordinal counts from ("the second drawer from the top")."""

    LEFT = "left"
    RIGHT = "right"
    TOP = "top"
    BOTTOM = "bottom"
    FRONT = "front"
    BACK = "back"


class RelationType(str, Enum):
    """Edge relation. ``source`` is the constrained entity, ``target`` the landmark."""

    LEFT_OF = "left_of"
    RIGHT_OF = "right_of"
    ABOVE = "above"
    BELOW = "below"
    NEXT_TO = "next_to"
    """Adjacent or nearest: "next to", "beside", "near", "nearest to", "closest to"."""
    FAR_FROM = "far_from"
    """Farthest: "the door farthest from the drawers", "furthest away from the sink"."""
    DIAGONAL_TO = "diagonal_to"
    """Across a corner, in another row and another column: "the door diagonal from the top left one",
    "diagonally opposite the left drawer"."""
    ATTACHED_TO = "attached_to"
    """Mounted on, part of or containing: "the handle on the left door", "the shelf in the fridge"."""
    IN_FRONT_OF = "in_front_of"
    BEHIND = "behind"
    BETWEEN = "between"
    """Always comes as two edges from the same source, one per landmark."""
    MATCHES = "matches"
    """At the landmark's position, not a place: "open the right door as far as the left one", "to the
    same angle as", "like the top drawer". The order's magnitude is the pose "matched"."""


@dataclass(frozen=True)
class Magnitude:
    """Typed amount m_i of Eq. typed_target; see ``MagnitudeType`` for how each type becomes a target."""

    type: MagnitudeType
    """Which of the five target types."""
    value: float | None = None
    """The amount in ``unit``; None for an endpoint. Relative values are signed along the action
    (negative for "less"). Parsed faithfully: "by 900%" gives 9.0, left to the target stage to reject."""
    unit: str | None = None
    """``"fraction"`` for fraction types, ``"rad"`` or ``"m"`` for metric types (SI), None for endpoint;
    ``"s"`` for a time said as a setting ("set the timer to 2 minutes"), ``"degC"`` for a temperature
    in degrees Celsius ("set the oven to 180 °C", "350 °F" converted) and ``"deg"`` for one whose scale
    is not said ("preheat the oven to 350", "set the oven to 180 degrees"): no joint takes those."""
    vague: bool = False
    """True when the value comes from a vague amount ("a little", "a crack"); see ``ParserConfig``."""
    pose: str | None = None
    """A position named by the part's pose rather than an amount: "upright" ("open the lid until it is
    upright", "set the screen upright"), the angle the part's geometry gives
    (``grounding.poses.upright_angle``); "rest" ("reset the drawer", "reset everything"), the joint's
    rest value; "before" ("put it back where it was", "undo that"), its value when the command began;
    or "matched" ("as far as the left door"), the position of the
    landmark of its ``matches`` relation. The type is absolute_metric, ``value`` and ``unit`` None;
    except for a step from the landmark's position ("10 degrees further than the left door", "a bit
    less than the left one"): a relative type with its value, taken from there; and a multiple of the
    landmark's opening ("twice as far as the left door", "half as wide as it"): absolute_fraction
    with the factor in ``value``; or "setting" ("turn the dial to cotton", "set the microwave to
    defrost"), a position named by what it does, its name in ``setting``."""
    setting: str | None = None
    """The name of a setting said instead of an amount (pose "setting"): "cotton", "defrost"."""
    closing: bool = False
    """True for a fraction of the way said with "close" and neither "to" nor "by" ("close it a third
    of the way", "close it halfway"): ``value`` is the openness 1 − v it leaves, a point on the way
    to closed, so a part already closed further is not opened back to it. False for "close it to
    70%", a position said outright."""

    def to_json(self) -> dict:
        out = {"type": self.type.value, "value": self.value, "unit": self.unit, "vague": self.vague}
        if self.pose is not None:
            out["pose"] = self.pose
        if self.setting is not None:
            out["setting"] = self.setting
        if self.closing:
            out["closing"] = True
        return out


ENDPOINT = Magnitude(MagnitudeType.ENDPOINT)


@dataclass(frozen=True)
class Ordinal:
    """Position of the referent in a row of similar parts, 1-based, counted from ``from_``.

    "the second drawer from the top" → (2, top); "the last door" → (1, right); "drawer 2" → (2, top).
    When the command names no end (``explicit`` False) the count starts from the reading-order end of
    the row the head usually forms: top for stacked parts (drawer, shelf, tray, rack, basket, bin),
    left for everything else; "last" counts from the opposite end. Grounding counts such an ordinal
    along the line the parts actually form when they line up the other way (three buttons in a
    column: from the top; drawers side by side: from the left).
    """

    index: int
    """1-based position."""
    from_: Side
    """The end counted from."""
    explicit: bool = True
    """False when ``from_`` is the default above rather than said in the command."""

    def to_json(self) -> dict:
        return {"index": self.index, "from": self.from_.value, "explicit": self.explicit}


@dataclass
class Directive:
    """One node d_i of the directive graph: a referring expression and what to do with it."""

    id: int
    """Index of this directive in ``DirectiveGraph.directives``."""
    text: str
    """The referring-expression span as written in the command ("the small glass door", "it")."""
    head: str
    """Canonical, singular head noun phrase ("door", "freezer door"); ``GENERIC_HEAD`` when none."""
    modifiers: list[str] = field(default_factory=list)
    """Canonical spatial modifiers among left/right/top/bottom/front/back/middle/inner/outer, in the
    order written (upper→top, lower→bottom, centre→middle, leftmost→left, rear→back...)."""
    superlative: bool = False
    """True when the modifiers ask for the extreme along their axis rather than a region: the "-most"
    and "-est" forms (leftmost, uppermost, highest), and "far", "very", "extreme" before a side ("the
    far left door"). A plain "top drawer" is a graded preference (False)."""
    attributes: list[str] = field(default_factory=list)
    """Non-spatial adjectives kept for the semantic query (small, glass, wooden, red, open...)."""
    ordinal: Ordinal | None = None
    """Ordinal or digit index ("the second drawer from the top", "drawer 2"), None if none."""
    action: Action | None = None
    """Canonical action v_i; None for a reference-only landmark or an unknown verb."""
    direction: Direction | None = None
    """Requested direction of motion, when the command states one."""
    magnitude: Magnitude = ENDPOINT
    """Typed amount m_i (Eq. typed_target); endpoint when the command gives no amount."""
    frame: Frame = Frame.CAMERA
    """Frame F_i of the spatial words."""
    stage: int = 1
    """Stage s_i, 1-based: directives of one stage run together, stages in order."""
    actionable: bool = True
    """η_i: False for a landmark that is only referred to ("the door" in "the drawer below the door")."""
    plural: bool = False
    """True for plurals and quantifiers ("all drawers", "both doors", "every door", "them")."""
    confidence: float = 1.0
    """Parser confidence c_i in [0, 1]; its complement feeds the null score (Eq. null_score)."""
    refers_to: int | None = None
    """For anaphora ("it", "them", "the same one"): id of the original mention this one copies."""
    exclude: list[int] = field(default_factory=list)
    """Ids of directives whose part this one must not be ("the other one", "the others")."""
    lacks: list[int] = field(default_factory=list)
    """Ids of reference-only negated directives naming parts this one must not carry ("the drawer
    without a handle", "the door with no knob")."""
    owner: str | None = None
    """Possessor or "of" complement naming the whole the part belongs to ("fridge" in "the fridge's
    left door"), or None."""
    count: int | None = None
    """How many parts a plural asks for when it says so ("both" → 2, "the two doors" → 2)."""
    negated: bool = False
    """True for "not the right one", "don't open the drawer": such a directive is never actionable."""
    verb: str | None = None
    """The verb as written, lemmatised ("pull out", "slide", "yeet"); None when the clause has none."""
    asks: bool = False
    """A yes/no question about the part's state, not an order ("is the left door open?", "are the
    drawers closed?"): nothing moves; grounding answers where the part stands."""
    complement: str | None = None
    """The word after the verb or its object that set the action, when one did: "open" in "push the door
    open", "off" in "take the lid off", "back" in "put the screen back"; None when the verb alone did."""
    in_turn: str | None = None
    """How a plural moves when the command says "one by one", "in turn", "from left to right": its
    parts one after another, from the named side ("left", "right", "top", "bottom") or in reading
    order ("reading": rows from the top, each from the left); None: all together."""
    stride: int | None = None
    """For "every other drawer" (2), "every third door" (3): of the plural's members in one row or
    column, every stride-th from the top or the left end (or from ``stride_from``); None otherwise."""
    stride_from: str | None = None
    """The end a stride counts from when said ("every other drawer from the bottom": "bottom")."""
    condition: int | None = None
    """Id of the question whose answer gates this order ("open the right door only if the drawer is
    closed": "is the drawer closed?"); it runs when the answer is yes (no, with ``unless``)."""
    unless: bool = False
    """The order runs when the answer to ``condition`` is no ("unless the drawer is open")."""
    either: int | None = None
    """Id of the first order of the "or" list this order is one of ("open the left door or the right
    door": either will do), None outside one."""
    some: bool = False
    """Any one part of the kind will do ("any door", "either door", "a door", "some drawer"): a
    condition on it ("unless a door is open") holds when it holds of one of them; a plural without it
    ("if both doors are closed", "if the doors are closed") holds when it holds of every one."""

    @property
    def query_text(self) -> str:
        """Text for the semantic query: attributes, owner and head, spatial words removed."""
        words = [*self.attributes]
        if self.owner:
            words.append(self.owner)
        words.append(self.head)
        return " ".join(words)

    def to_json(self) -> dict:
        return {
            "id": self.id,
            "text": self.text,
            "head": self.head,
            "modifiers": list(self.modifiers),
            "ordinal": self.ordinal.to_json() if self.ordinal is not None else None,
            "action": self.action.value if self.action is not None else None,
            "direction": self.direction.value if self.direction is not None else None,
            "magnitude": self.magnitude.to_json(),
            "frame": self.frame.value,
            "stage": self.stage,
            "actionable": self.actionable,
            "plural": self.plural,
            "confidence": self.confidence,
            "superlative": self.superlative,
            "attributes": list(self.attributes),
            "query_text": self.query_text,
            "refers_to": self.refers_to,
            "exclude": list(self.exclude),
            "lacks": list(self.lacks),
            "owner": self.owner,
            "count": self.count,
            "negated": self.negated,
            "verb": self.verb,
            "complement": self.complement,
            "asks": self.asks,
            "stride": self.stride,
            "stride_from": self.stride_from,
            "in_turn": self.in_turn,
            "condition": self.condition,
            "unless": self.unless,
            "either": self.either,
            "some": self.some,
        }


@dataclass(frozen=True)
class Relation:
    """Edge (i, j, relation): ``source`` is constrained relative to the landmark ``target``."""

    source: int
    """Id of the constrained directive ("the drawer" in "the drawer below the left door")."""
    target: int
    """Id of the landmark directive ("the left door")."""
    relation: RelationType
    """Which relation."""
    frame: Frame = Frame.CAMERA
    """Frame in which left_of/right_of/in_front_of/behind are read."""

    def to_json(self) -> dict:
        return {
            "source": self.source,
            "target": self.target,
            "relation": self.relation.value,
            "frame": self.frame.value,
        }


@dataclass
class DirectiveGraph:
    """A parsed command: directives (nodes) and relations (edges)."""

    command: str
    """The command as given."""
    directives: list[Directive] = field(default_factory=list)
    """Nodes, ``directives[i].id == i``; a landmark comes after the directive it constrains."""
    relations: list[Relation] = field(default_factory=list)
    """Edges between directive ids."""

    def stages(self) -> list[int]:
        """The stage numbers present, ascending (1, 2, ...; empty for a graph without directives)."""
        return sorted({d.stage for d in self.directives})

    def actionable(self) -> list[Directive]:
        """The directives to act on (η_i = 1), in id order."""
        return [d for d in self.directives if d.actionable]

    def to_json(self) -> dict:
        """The CLI's ``--json`` shape; keys beyond the documented ones are extras for debugging."""
        return {
            "command": self.command,
            "directives": [d.to_json() for d in self.directives],
            "relations": [r.to_json() for r in self.relations],
        }
