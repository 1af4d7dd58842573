"""Hostile and random inputs: the grounder and the loaders answer or refuse cleanly, never crash;
outputs are deterministic across runs and processes."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from artlang_warp.asset import load_asset
from artlang_warp.encoders import HashingTextEncoder
from artlang_warp.errors import ArtLangError, AssetError
from artlang_warp.grounding import ground

ENC = HashingTextEncoder()
ASSETS = {f"{c}:{s}": load_asset(f"procedural:{c}:{s}") for c, s in
          [("cabinet", 4), ("fridge", 1), ("oven", 2), ("laptop", 0), ("dresser", 3), ("washing_machine", 0)]}

VERBS = ["open", "close", "pull out", "push in", "turn", "rotate", "press", "lift", "slide", "yeet", "shut",
         "open up", "crack open", "move"]
NOUNS = ["door", "drawer", "lid", "knob", "button", "handle", "seat", "thing", "fridge", "doors", "drawers", "it"]
MODS = ["", "left", "right", "top", "bottom", "middle", "second", "upper", "its left", "my right", "small"]
AMOUNTS = ["", "halfway", "fully", "by 20 degrees", "to 30%", "by 10 cm", "5 cm more", "a little", "by 900%",
           "to 1e9 degrees", "by -3 m", "a quarter of the way", "another 15 degrees", "all the way"]
RELS = ["", "below the left door", "above the bottom drawer", "next to the knob", "between the doors",
        "on the left door", "behind the body"]
GLUE = [", then ", " and ", " after that ", "; "]


def _command(draw) -> str:
    n = draw(st.integers(1, 3))
    parts = []
    for _ in range(n):
        bits = [draw(st.sampled_from(VERBS)), "the", draw(st.sampled_from(MODS)), draw(st.sampled_from(NOUNS)),
                draw(st.sampled_from(RELS)), draw(st.sampled_from(AMOUNTS))]
        parts.append(" ".join(b for b in bits if b))
    out = parts[0]
    for p in parts[1:]:
        out += draw(st.sampled_from(GLUE)) + p
    return out


commands = st.composite(lambda draw: _command(draw))()


def _check_result(asset, res) -> None:
    doc = res.to_json()
    text = json.dumps(doc, allow_nan=False)  # valid JSON, no NaN/Inf anywhere
    assert set(json.loads(text)) >= {"command", "directives", "configuration"}
    movable = {j.name: j for j in asset.graph.movable_joints}
    assert set(doc["configuration"]) == set(movable)
    for d in doc["directives"]:
        assert d["status"] in ("executed", "abstained", "rejected")
        assert isinstance(d["candidates"], list)
        if d["status"] != "executed":
            assert d["target"] is None
            assert d["question"] or d["reason"]
        if d["target"] is not None:
            j = movable[d["joint"]]
            v = d["target"]["value"]
            assert math.isfinite(v)
            assert j.contains(v, tol=1e-9), (d, j.lower, j.upper)
            assert d["target"]["unit"] == j.unit
    for name, v in doc["configuration"].items():
        assert movable[name].contains(v, tol=1e-9)


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(key=st.sampled_from(sorted(ASSETS)), command=commands)
def test_grounder_always_returns_valid_json_with_targets_in_range(key, command):
    asset = ASSETS[key]
    try:
        res = ground(asset, command, encoder=ENC)
    except ArtLangError:
        return  # a clean refusal (e.g. an unparsable amount) is an answer
    _check_result(asset, res)


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(key=st.sampled_from(sorted(ASSETS)), command=st.text(max_size=120))
def test_grounder_on_arbitrary_text(key, command):
    asset = ASSETS[key]
    try:
        res = ground(asset, command, encoder=ENC)
    except ArtLangError:
        return
    _check_result(asset, res)


def test_grounder_with_random_states_keeps_targets_in_range():
    rng = np.random.default_rng(3)
    asset = ASSETS["cabinet:4"]
    for _ in range(40):
        state = {j.name: float(rng.uniform(j.lower, j.upper)) for j in asset.graph.movable_joints if j.lower is not None}
        res = ground(asset, "open the left door 30% more, then pull the top drawer out by 10 cm", state=state, encoder=ENC)
        _check_result(asset, res)


BASE_URDF = """<?xml version="1.0"?>
<robot name="box">
  <link name="base"><visual><geometry><box size="0.5 0.4 0.8"/></geometry></visual></link>
  <link name="door"><visual><origin xyz="0.2 0 0"/><geometry><box size="0.4 0.02 0.7"/></geometry></visual></link>
  <link name="drawer"><visual><geometry><cylinder radius="0.05" length="0.1"/></geometry></visual></link>
  <joint name="hinge" type="revolute"><parent link="base"/><child link="door"/>
    <origin xyz="0.25 -0.2 0.4" rpy="0 0 0"/><axis xyz="0 0 1"/><limit lower="0" upper="1.57" effort="5" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="base"/><child link="drawer"/>
    <origin xyz="0.25 0.1 0.2"/><axis xyz="1 0 0"/><limit lower="0" upper="0.3" effort="5" velocity="1"/></joint>
</robot>
"""

_TOKENS = ["nan", "inf", "-inf", "1e308", "0 0 0", "", "-1", "<", "&", "\"", "base", "hinge", "continuous",
           "floating", "revolute", "1 2", "&lol;", "<!DOCTYPE r [<!ENTITY lol 'x'>]>", "../x.obj", "/etc/passwd"]


@st.composite
def urdf_mutations(draw):
    text = BASE_URDF
    for _ in range(draw(st.integers(1, 4))):
        kind = draw(st.sampled_from(["replace_value", "delete", "duplicate", "insert"]))
        if kind == "replace_value":
            quotes = [i for i, c in enumerate(text) if c == '"']
            if len(quotes) >= 2:
                k = draw(st.integers(0, len(quotes) // 2 - 1)) * 2
                a, b = quotes[k], quotes[k + 1]
                text = text[:a + 1] + draw(st.sampled_from(_TOKENS)) + text[b:]
        elif kind == "delete":
            a = draw(st.integers(0, len(text) - 1))
            text = text[:a] + text[a + draw(st.integers(1, 40)):]
        elif kind == "duplicate":
            lines = text.splitlines(keepends=True)
            i = draw(st.integers(0, len(lines) - 1))
            lines.insert(i, lines[i])
            text = "".join(lines)
        else:
            a = draw(st.integers(0, len(text)))
            text = text[:a] + draw(st.sampled_from(_TOKENS)) + text[a:]
    return text


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(text=urdf_mutations())
def test_urdf_mutations_load_or_fail_cleanly(tmp_path, text):
    path = tmp_path / "robot.urdf"
    path.write_text(text, encoding="utf-8")
    before = path.read_bytes()
    try:
        asset = load_asset(path)
    except AssetError:
        pass
    else:
        g = asset.graph
        for j in g.joints:
            assert np.all(np.isfinite(j.twist)) and np.all(np.isfinite(j.J0))
        for p in g.parts.values():
            assert np.all(np.isfinite(p.vertices))
    assert path.read_bytes() == before  # inputs are never modified


def _export_bytes(tmp: Path, tag: str) -> dict[str, bytes]:
    from artlang_warp.exporters import export_urdf, export_usd

    asset = load_asset("procedural:cabinet:4")
    export_urdf(asset, tmp / tag / "a.urdf", state={j.name: j.q1 for j in asset.graph.movable_joints}, verify=False)
    export_usd(asset, tmp / tag / "a.usda", verify=False)
    return {str(p.relative_to(tmp / tag)): p.read_bytes() for p in sorted((tmp / tag).rglob("*")) if p.is_file()}


def test_exports_are_byte_identical_across_runs(tmp_path):
    a = _export_bytes(tmp_path, "one")
    b = _export_bytes(tmp_path, "two")
    assert a.keys() == b.keys() and a == b


_SCRIPT = """
import json, sys
from artlang_warp.asset import load_asset
from artlang_warp.encoders import HashingTextEncoder
from artlang_warp.exporters import export_urdf
a = load_asset("procedural:dresser:3")
r = a.ground("open the second drawer from the top halfway, then close it", encoder=HashingTextEncoder())
export_urdf(a, sys.argv[1], state=r.configuration, verify=False)
print(json.dumps(r.to_json()))
"""


def test_grounding_and_exports_are_identical_across_processes(tmp_path):
    outs = []
    env = {**os.environ, "PYTHONHASHSEED": "random"}
    for i in range(2):
        urdf = tmp_path / f"p{i}" / "a.urdf"
        proc = subprocess.run([sys.executable, "-c", _SCRIPT, str(urdf)], capture_output=True, text=True, env=env,
                              timeout=300, check=True)
        outs.append((proc.stdout, urdf.read_bytes()))
    assert outs[0] == outs[1]
