"""The paper's hyperparameters, in one place, each beside the equation it belongs to.

Every stage reads its defaults from here; nothing else in the package hard-codes these values.
Config objects are frozen dataclasses: build a modified copy with ``dataclasses.replace``.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "GroundingConfig",
    "BindingConfig",
    "FieldConfig",
    "ActuationConfig",
    "Limits",
    "RecoveryConfig",
    "AlignmentConfig",
    "DEFAULT_GROUNDING",
    "SEED_GROUNDING",
    "SEED_ACTUATION",
    "DEFAULT_BINDING",
    "DEFAULT_FIELD",
    "DEFAULT_ACTUATION",
    "LIMITS",
    "DEFAULT_RECOVERY",
    "DEFAULT_ALIGNMENT",
]


@dataclass(frozen=True)
class GroundingConfig:
    """Weights of the structured grounding energy (Sec. "Directive Graph and Structured Grounding")."""

    lambda_sem: float = 1.63
    """λ_sem, weight of the semantic score in the unary term (Eq. structured_assignment)."""
    lambda_sp: float = 0.23
    """λ_sp, weight of the spatial score (Eq. structured_assignment)."""
    lambda_act: float = 0.53
    """λ_act, weight of the action score (Eq. structured_assignment)."""
    lambda_rel: float = 1.0
    """λ_R, weight of the pairwise relational term (Eq. structured_assignment)."""
    g_r: tuple[float, float, float, float, float, float] = (0.08, 0.52, 0.0, 0.0, 0.0, 0.0)
    """Linear relation scorer over the oriented 6-D feature (Eq. relation_score)."""
    beta: float = 0.6
    """β, mix of anchor similarity and dense-field LSE in the semantic score (Eq. semantic_score)."""
    component_offset: float = 0.1
    """δ_c: a part whose own mesh carries a component (a handle modelled in a door's link) scores the
    component's name this much below a part that is that component (``scores._with_components``;
    not a paper hyperparameter: the paper's parts are whole links)."""
    tau_f: float = 0.1
    """τ_f, temperature of the dense log-sum-exp pooling (Eq. semantic_score)."""
    b_null: float = 0.43
    """b_null, bias of the null node (Eq. null_score)."""
    w_ent: float = 0.25
    """w_ent, weight of the semantic entropy in the null node (Eq. null_score)."""
    w_conf: float = 1.0
    """w_conf, weight of the parser's lack of confidence in the null node (Eq. null_score)."""
    tau_s: float = 0.1
    """τ_s, temperature of the semantic softmax whose entropy feeds the null node (Eq. null_score)."""
    gamma: float = 0.005
    """γ, structured-margin threshold below which a directive abstains (Eq. structured_margin)."""
    object_match: float = 0.85
    """An open/close phrase whose cosine similarity to one of the object's names (its category, its
    static parts' labels) is at least this, and higher than to any moving part's anchor, names the
    whole object ("open the fridge") and is grounded on the object's doors, lids and drawers."""
    field_tie: float = 0.02
    """Dense-field scores of parts bound to the same phrase that differ by less than this are
    distillation noise, not evidence: they are averaged before the semantic score (Eq. semantic_score),
    so same-noun siblings tie and the margin test abstains unless space or relations separate them."""


@dataclass(frozen=True)
class ActuationConfig:
    """Calibrated actuation (Sec. "Calibrated Language-to-Joint Actuation")."""

    endpoint_margin: float = 0.1
    """Open/close commands abstain when |p(open) − p(closed)| is below this (Eq. endpoint_classifier)."""
    sweep: tuple[float, ...] = (-1.0, -0.5, 0.0, 0.5, 1.0)
    """Extrapolation values s of the sweep q(s) = q(0) + s(q(1) − q(0)) (Eq. linear_fraction)."""
    clip_seconds: float = 1.0
    """Duration of one stage of the smoothstep clip h(t) = 3t² − 2t³ (Eq. smooth_trajectory), seconds."""
    endpoint_weights: tuple[float, float, float] = (6.0, 4.0, 3.0)
    """Weights of the two-way endpoint classifier (Eq. endpoint_classifier) on the per-state features
    (fraction of the part outside the static base's box, centroid distance from the base's centre,
    protrusion along the front), each normalised by the base's size."""
    endpoint_samples: int = 512
    """Surface samples per part for the endpoint features."""


@dataclass(frozen=True)
class BindingConfig:
    """Open-vocabulary part binding (Eqs. proposal_cost, partial_matching)."""

    tau_dummy: float = 0.5
    """Cost of a part's private dummy in the Hungarian assignment (Eq. partial_matching)."""


@dataclass(frozen=True)
class FieldConfig:
    """Dense semantic field distillation (Eq. field_distillation)."""

    lr: float = 1e-3
    """Adam learning rate."""
    views: int = 8
    """Orbit views K."""
    image_size: int = 128
    """Side of the square distillation renders, in pixels."""
    max_steps: int = 2000
    """Upper bound on optimisation steps; distillation stops earlier when the loss plateaus."""


@dataclass(frozen=True)
class RecoveryConfig:
    """Mesh-input joint recovery by correspondence-free registration of the two observed states
    (Sec. "Semantic-Kinematic Asset Representation"; ``artlang_warp.asset.recover``).

    Distances marked "× floor" are multiples of the sampling floor: the symmetric fit two independent
    samplings of the same surface reach (it grows with noise and with sparse sampling), so the same
    thresholds hold for clean meshes and for 5 mm noisy scans.
    """

    trim: float = 0.9
    """Fraction of nearest-neighbour matches kept by each trimmed ICP step."""
    fit_trim: float = 0.98
    """Fraction of nearest-neighbour distances kept by the fit that ranks readings: looser trimming
    would let a reading ignore a handle's posts or a knob's pointer (a few % of the surface)."""
    start_angles_deg: tuple[float, ...] = tuple(float(a) for a in range(-150, 181, 30) if a != 0)
    """Start rotations about each candidate axis (frame axes, principal axes) of the multi-start ICP."""
    screen_points: int = 96
    """Source samples with which every start is screened by one nearest-neighbour pass."""
    screen_keep: int = 8
    """Distinct screened starts that go on to the coarse ICP."""
    coarse_points: int = 200
    """Source samples per start in the coarse multi-start stage."""
    coarse_iterations: int = 8
    """ICP iterations of the coarse stage."""
    keep_candidates: int = 4
    """Distinct coarse optima refined and compared."""
    keep_ratio: float = 3.0
    """Coarse optima whose trimmed distance exceeds this × the best one are dropped before refinement."""
    fine_points: int = 400
    """Source samples per candidate in the refinement stage."""
    fine_iterations: int = 10
    """ICP iterations of the refinement stage."""
    polish_points: int = 1000
    """Source samples of the final (and the constrained joint-model) ICP runs of the chosen motion."""
    polish_iterations: int = 20
    """ICP iterations of the final runs (every run stops once its step is below 2e-4 of the part's size)."""
    fit_points: int = 1000
    """Samples per direction queried by the symmetric fit (against all samples of the other state)."""
    distinct_separation: float = 0.1
    """Two motions are the same optimum when they put the part's samples within this RMS distance,
    as a fraction of the part's RMS radius."""
    symmetry_ratio: float = 1.2
    """A part is rotationally symmetric about a principal axis when a 90° or 120° turn about it moves
    its samples onto themselves within this × floor (a turn of a round knob is invisible)."""
    ambiguity_separation: float = 0.15
    """A tied reading is another reading (not the same one, half converged) when it puts the part's
    samples this RMS distance away, as a fraction of the part's RMS radius."""
    inlier_factor: float = 3.0
    """A sample is an inlier when its nearest neighbour after the motion is within this × floor."""
    tie_rel: float = 0.05
    """Fits within (1 + tie_rel) × best + tie_abs × floor are ties: geometry cannot separate them."""
    tie_abs: float = 0.05
    """See ``tie_rel`` (× floor)."""
    contact_reach: float = 0.03
    """Two parts touch (may be attached, may vouch for each other's reading) when within three
    floors or this × the larger part's extent (PartNet handles float 2 cm off a 1.4 m door)."""
    share_rel: float = 0.25
    """A touching, larger moving part's motion explains this part (a handle on a door: attach it) when
    its fit is within (1 + share_rel) × this part's best + share_abs × the larger of the two floors."""
    share_abs: float = 0.25
    """See ``share_rel`` (× floor; the parent's motion is only as precise as its own floor)."""
    share_distance: float = 0.5
    """...and when ICP started from that motion stays within this × the larger floor of it (RMS over
    the part's samples): a drawer next to one pulled 1 cm less drifts that centimetre away."""
    share_size: float = 0.8
    """...and when the part's extent is at most this × the other part's (handles, knobs, dials; not a
    second drawer of the same size that happens to slide alike)."""
    model_rel: float = 0.1
    """A joint model (fixed, prismatic, revolute) explains the motion when its fit is within
    (1 + model_rel) × the free rigid fit + model_abs × floor; the simplest such model is chosen."""
    model_abs: float = 0.25
    """See ``model_rel`` (× floor)."""
    half_turn_deg: float = 10.0
    """A turn within this of 180° looks the same both ways round: its sense is the one whose half-way
    pose sweeps less of the part into the base's box (a door opens away from its cabinet), and the
    joint is flagged when the two senses sweep alike."""
    snap_deg: float = 10.0
    """Axis snapping: a revolute or prismatic axis within this many degrees of one of the frame's or
    the base's principal axes is re-read about that axis (0 turns snapping off); the fit test below
    keeps a truly tilted hinge, whose snapped reading moves the part visibly off its observed pose..."""
    snap_rel: float = 0.05
    """...and the snapped motion replaces the free one when its fit is within (1 + snap_rel) × the
    free model's fit + snap_abs × floor: a round door turned about its hinge fits the same whatever
    spin about its normal ICP lands on, and the object's own axis is the reading to keep."""
    snap_abs: float = 0.1
    """See ``snap_rel`` (× floor)."""
    polish_step: float = 2.0
    """Hinge polish (``recover.polish_turn``): first step of the compass search over the pivot and
    angle of a revolute joint, × floor; halved after each round without a better fit."""
    polish_min_step: float = 0.25
    """Hinge polish: the search stops once its step is below this × floor."""
    polish_gain: float = 0.05
    """Hinge polish: the polished hinge replaces the registered one only when it lowers the fit by
    more than this × floor (smaller gains are sampling noise and would move exact hinges)."""
    pivot_weight: float = 0.5
    """Plausibility prior: weight of the axis's offset from the part (÷ the part's radius about the
    axis) against the rotation angle (÷ π). Hinges lie on their part; symmetric readings do not."""
    translation_weight: float = 0.1
    """Plausibility prior: weight of the translation (÷ the part's RMS radius)."""
    centre_weight: float = 0.5
    """Plausibility prior: weight of a large turn about the part's own middle (1 − the mean resultant
    length of the part's directions around the axis); hinges have their part on one side."""
    alignment_weight: float = 0.5
    """Plausibility prior: weight of 1 − |cos| between the axis and the nearest of the frame's and the
    base's principal axes (joint axes of made objects follow the object's axes)."""
    ambiguity_margin: float = 0.4
    """A tied, materially different reading whose plausibility is within this of the chosen one makes
    the joint ambiguous (a slab lid opened 150° also reads as a 180° flip about a tilted axis, 0.3
    worse; opened 120° the flip is 0.55 worse and the hinge is trusted)."""
    type_margin: float = 0.8
    """A tied reading of another joint type within this plausibility makes the joint ambiguous (a
    symmetric slab turned 180° about its edge equals a slide; both are reported, neither trusted)."""
    flip_angle_deg: float = 150.0
    """A tied reading turned from the chosen one by less than this reveals a symmetry of order three
    or more (a round knob): the joint is ambiguous whatever the prior says. 180° flips are left to
    the prior."""
    fit_ratio_good: float = 1.6
    """Fit ÷ floor at or below which the fit gets full confidence."""
    fit_ratio_bad: float = 4.0
    """Fit ÷ floor at or above which the fit gets zero confidence."""
    inlier_good: float = 0.9
    """Inlier fraction at or above which the fit gets full confidence."""
    inlier_bad: float = 0.5
    """Inlier fraction at or below which the fit gets zero confidence."""
    motion_snr_good: float = 20.0
    """Observed motion (RMS displacement of the part's samples) ÷ floor at which the axis estimate is
    trusted fully; below it the confidence falls linearly to zero at zero motion."""
    resolution_good: float = 20.0
    """A part read as fixed is trusted fully when its extent is at least this × its floor..."""
    resolution_bad: float = 5.0
    """...and not at all at this ×: under 5 mm noise a 3 cm button pressed by 4 mm looks still."""
    low_confidence: float = 0.5
    """Joints whose confidence is below this are flagged ``low_confidence``."""


@dataclass(frozen=True)
class AlignmentConfig:
    """Protocol of the language-alignment metrics L-Sem, L-Spat and L-M (the seed's Sec.
    "Language-Alignment Metrics", Table ablation), in the mesh-input setting."""

    trajectory_s: tuple[float, ...] = (-1.0, -0.5, 0.0, 0.5, 1.0)
    """Normalized joint coordinates s (0: first observed state, 1: second) at which L-M compares poses."""
    chamfer_samples: int = 10_000
    """Surface samples of the moving parts for the trajectory Chamfer distance."""
    heldout_azimuths_deg: tuple[float, ...] = (-67.5, -22.5, 22.5, 67.5)
    """Azimuths of the held-out views from the asset's front; the distillation orbit uses multiples of
    360°/K (45° for K = 8), so none of these coincides with a training view."""
    heldout_elevations_deg: tuple[float, ...] = (10.0, 40.0)
    """Elevations of the held-out views (the distillation orbit is at 25°)."""
    heldout_size: int = 128
    """Side of the held-out renders, pixels."""
    noise: str = "default"
    """Noise level of the simulated VLM (proposals and dense maps)."""
    distill_views: int = 8
    """Orbit views K of the distillation."""
    distill_size: int = 64
    """Side of the distillation renders inside the evaluation (the ``artlang label`` default is 128)."""
    distill_samples: int = 2048
    """Surface samples carrying the field inside the evaluation."""


@dataclass(frozen=True)
class Limits:
    """Bounds on untrusted input (issue: reliability). Raising them is an explicit user choice."""

    max_command_chars: int = 2000
    max_parts: int = 512
    max_mesh_vertices: int = 5_000_000
    max_mesh_faces: int = 10_000_000
    max_proposals: int = 1024
    max_urdf_bytes: int = 50_000_000


SEED_GROUNDING = GroundingConfig()
"""The seed paper's grounding weights, as printed in the paper."""
SEED_ACTUATION = ActuationConfig()
"""The seed's actuation settings with hand-set endpoint weights."""


def _trained(seed_grounding: GroundingConfig, seed_actuation: ActuationConfig):
    """The learned weights shipped in ``train/weights_v1.json`` (structural SVM, Eq. training_objective,
    γ calibrated on validation), over the seed's values; the seed's values when the file is absent."""
    import json
    from dataclasses import replace
    from pathlib import Path

    path = Path(__file__).with_name("train") / "weights_v1.json"
    try:
        doc = json.loads(path.read_text(encoding="utf-8"))
        if doc.get("format") != "artlang_warp.weights" or doc.get("version") != 1:
            return seed_grounding, seed_actuation
        gw, aw = doc["grounding"], doc["actuation"]
        grounding = replace(seed_grounding, **{k: (tuple(float(x) for x in v) if k == "g_r" else float(v))
                                               for k, v in gw.items()})
        actuation = replace(seed_actuation, endpoint_weights=tuple(float(x) for x in aw["endpoint_weights"]))
    except (OSError, ValueError, KeyError, TypeError):
        return seed_grounding, seed_actuation
    return grounding, actuation


DEFAULT_GROUNDING, DEFAULT_ACTUATION = _trained(SEED_GROUNDING, SEED_ACTUATION)
"""The defaults every stage uses: the learned weights (see ``SEED_GROUNDING`` for the paper's)."""
DEFAULT_BINDING = BindingConfig()
DEFAULT_FIELD = FieldConfig()
LIMITS = Limits()
DEFAULT_RECOVERY = RecoveryConfig()
DEFAULT_ALIGNMENT = AlignmentConfig()


@dataclass(frozen=True)
class ParserConfig:
    """Typed command parser (Sec. "Language-conditioned control graph"; ``artlang_warp.language``).

    Vague amounts become fractions of the joint's range (Eq. typed_target); the parser confidence c_i
    starts at 1 and is multiplied by each ``conf_*`` factor that applies; 1 − c_i feeds the null
    score (Eq. null_score), so doubtful parses abstain more readily.
    """

    vague_crack: float = 0.1
    """"a crack", "ajar", "crack open": fraction of the range."""
    vague_slight: float = 0.15
    """"slightly", "a tiny bit", "a touch", "just a bit"."""
    vague_little: float = 0.25
    """"a little", "a bit"; also a bare "more"/"further"/"less" ("open it more")."""
    vague_some: float = 0.35
    """"somewhat", "some", "a fair bit"."""
    vague_partial: float = 0.5
    """"partially", "partly", "part way"."""
    vague_lot: float = 0.5
    """"a lot", "much", "a good deal"; mostly used relatively ("a lot more")."""
    vague_mostly: float = 0.75
    """"mostly", "most of the way"."""
    vague_nearly: float = 0.9
    """"almost fully", "nearly all the way"."""
    setting_low: float = 0.15
    """The "low" setting ("turn the burner to low", "put it on low heat"): on, just past the low end
    (0 % is off: "to zero", "to the minimum"); "medium" is halfway and "high" the far end."""
    vague_few: float = 3.0
    """Count meant by "a few" before a unit ("a few degrees" → 3°, "a few cm" → 3 cm)."""
    vague_several: float = 5.0
    """Count meant by "several" before a unit."""
    conf_vague: float = 0.7
    """Factor for a vague amount."""
    conf_bare_number: float = 0.6
    """Factor for an amount without a unit or "%" ("open it to 30"): read as a percentage if > 1."""
    conf_typo: float = 0.9
    """Factor per word of the directive's clause corrected by edit distance 1."""
    conf_unknown_verb: float = 0.3
    """Factor for a clause whose verb is not in the lexicon ("yeet the drawer")."""
    conf_no_verb: float = 0.35
    """Factor for a clause with no verb and no open/closed complement ("the left door")."""
    conf_ambiguous_verb: float = 0.8
    """Factor for a verb read without its particle ("push the door" → close, "pull the lid" → open,
    "move the door" without a direction)."""
    conf_generic_head: float = 0.6
    """Factor for a referring expression without a noun ("the left one" with nothing to inherit)."""
    conf_unresolved: float = 0.5
    """Factor for an anaphor without antecedent ("close it" as the whole command)."""
    conf_disjunction: float = 0.6
    """Factor for entities joined by "or" (the command leaves the choice open)."""
    conf_stray: float = 0.9
    """Factor per word of the clause that filled no slot."""
    max_relation_depth: int = 6
    """Deepest chain of landmarks parsed ("the drawer below the door next to the fridge...")."""


DEFAULT_PARSER = ParserConfig()
__all__ += ["ParserConfig", "DEFAULT_PARSER"]
