"""Learning the grounding weights (structural SVM, Eq. training_objective) and the endpoint classifier."""

from .energy import WEIGHT_NAMES, EnergyTerms, build_problem, config_from_weights, energy_terms, weights_of
from .features import FEATURE_DIM, features, joint_features
from .svm import (
    WEIGHTS_PATH,
    WEIGHTS_VERSION,
    build_examples,
    endpoint_dataset,
    load_trained_actuation,
    load_trained_config,
    load_weights,
    save_weights,
    train_endpoint,
    train_ssvm,
)

__all__ = [
    "WEIGHT_NAMES",
    "FEATURE_DIM",
    "EnergyTerms",
    "energy_terms",
    "build_problem",
    "weights_of",
    "config_from_weights",
    "features",
    "joint_features",
    "build_examples",
    "train_ssvm",
    "endpoint_dataset",
    "train_endpoint",
    "save_weights",
    "load_weights",
    "load_trained_config",
    "load_trained_actuation",
    "WEIGHTS_PATH",
    "WEIGHTS_VERSION",
]
