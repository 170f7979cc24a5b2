"""policy.onnx: onnxruntime gives the .pt2 program's actions (float32, 3e-5 absolute on u_p) at any batch
size, for every shipped policy and a freshly exported preview actor; docs/deployment.md's snippet runs."""

import json
import re
import shutil
from pathlib import Path

import numpy as np
import onnxruntime as ort
import pytest
import torch
from tensordict import TensorDict

from ahc.agents import AgentConfig, make_agent
from ahc.agents.export import META, ONNX, ONNX_OPSET, PROGRAM, builtin_policies, export_onnx, export_policy
from ahc.agents.export import resolve_policy_path
from ahc.agents.networks import DeterministicPolicy, with_first_layer
from ahc.envs.observation import ObservationLayout
from ahc.prediction.preview import PreviewConfig

REPO = Path(__file__).resolve().parents[1]
ATOL = 3e-5  # on u_p in [-10, 10] (3e-6 of u_max): float32 Gemm in onnxruntime against addmm in torch; these wide
# observations drive ddpg_robust's features to ~1e3 (errors over a 1 cm scale), where it differs by up to 1.1e-5
# (session 22's, one frame: 9.5e-6)
BATCHES = (1, 37, 1000)


def _session(path: Path) -> ort.InferenceSession:
    options = ort.SessionOptions()
    options.intra_op_num_threads = 1
    return ort.InferenceSession(str(path), options, providers=["CPUExecutionProvider"])


def _check_against_program(folder: Path) -> float:
    """Largest |onnx - pt2| over random observations at each batch size; checks policy.json's onnx entry."""
    meta = json.loads((folder / META).read_text())
    n_obs = ObservationLayout.from_meta(meta).width
    assert meta["onnx"] == {"file": ONNX, "opset": ONNX_OPSET, "input": "observation", "output": "action",
                            "n_obs": n_obs, "dtype": "float32", "batch": "dynamic"}
    session = _session(folder / ONNX)
    assert [(i.name, i.shape) for i in session.get_inputs()] == [("observation", ["batch", n_obs])]
    assert [(o.name, o.shape) for o in session.get_outputs()] == [("action", ["batch", 1])]
    module = torch.export.load(folder / PROGRAM).module()
    exact = _float64_policy(module, meta)
    rng, worst, rounding = np.random.default_rng(0), 0.0, 0.0
    for batch in BATCHES:
        obs = (rng.standard_normal((batch, n_obs)) * [0.5, 0.5, 2.0, 1.0, *[2.0] * (n_obs - 4)]).astype(np.float32)
        got = session.run(["action"], {"observation": obs})[0]
        expected = module(torch.from_numpy(obs)).numpy()
        assert got.shape == expected.shape == (batch, 1) and got.dtype == np.float32
        worst = max(worst, float(np.abs(got - expected).max()))
        rounding = max(rounding, float(np.abs(expected - exact(torch.from_numpy(obs).double()).numpy()).max()))
    # the two float32 programs agree as well as the .pt2 agrees with the same weights in float64: a folded
    # predictor's large, cancelling weights (ddpg_allsea) leave ~1e-4 of float32 rounding on u_p
    assert worst <= max(ATOL, 2 * rounding)
    return worst


def _float64_policy(module: torch.nn.Module, meta: dict) -> DeterministicPolicy:
    """The exported program's weights (w0, b0, ..., skip) as a float64 `DeterministicPolicy`."""
    return with_first_layer(module, lambda w: w, meta["u_max"], residual=meta.get("base") is not None).double()


@pytest.mark.parametrize("name", builtin_policies())
def test_every_shipped_policy_has_an_onnx_file_that_gives_its_actions(name):
    _check_against_program(resolve_policy_path(f"builtin:{name}"))


def test_export_policy_writes_an_onnx_file_with_the_actors_actions(tmp_path):
    agent = make_agent(AgentConfig(), 10.0, 2, layout=ObservationLayout(preview=5))
    preview = PreviewConfig(steps=5, stride=3).to_dict()
    export_policy(agent.policy(), tmp_path / "policy", {"dt": 0.1, "n_substeps": 10, "u_max": 10.0,
                                                        "preview": preview})
    assert sorted(p.name for p in (tmp_path / "policy").iterdir()) == [META, ONNX, PROGRAM]  # no temporaries
    meta = json.loads((tmp_path / "policy" / META).read_text())
    assert (meta["dt"], meta["n_substeps"], meta["u_max"], meta["preview"]) == (0.1, 10, 10.0, preview)
    _check_against_program(tmp_path / "policy")
    obs = torch.randn(37, 9) * 2  # the TorchRL actor too, not only its exported program
    expected = agent.actor(TensorDict({"observation": obs}, [37]))["action"].detach().numpy()
    got = _session(tmp_path / "policy" / ONNX).run(["action"], {"observation": obs.numpy()})[0]
    np.testing.assert_allclose(got, expected, rtol=0, atol=ATOL)


def test_export_onnx_adds_the_onnx_file_to_a_folder_with_only_the_program(tmp_path):
    folder = tmp_path / "old"
    shutil.copytree(resolve_policy_path("builtin:ddpg"), folder)
    (folder / ONNX).unlink()
    meta = json.loads((folder / META).read_text())
    del meta["onnx"]
    (folder / META).write_text(json.dumps(meta))
    program = (folder / PROGRAM).read_bytes()
    assert export_onnx(folder) == folder / ONNX
    assert (folder / PROGRAM).read_bytes() == program
    assert {k: v for k, v in json.loads((folder / META).read_text()).items() if k != "onnx"} == meta
    _check_against_program(folder)


def test_the_deployment_snippet_runs_a_shipped_policy(monkeypatch):
    blocks = re.findall(r"```python\n(.*?)```", (REPO / "docs" / "deployment.md").read_text(), re.S)
    assert len(blocks) == 1
    monkeypatch.chdir(REPO)  # the snippet's folder is ahc/data/policies/ddpg
    scope: dict = {}
    exec(blocks[0], scope)
    module = torch.export.load(REPO / "ahc" / "data" / "policies" / "ddpg" / PROGRAM).module()
    assert (scope["dt"], scope["u_max"]) == (0.1, 10.0)
    for z_w, zdot_w, z_winch, zdot_winch, r in ((0.0, 0.0, 0.0, 0.0, 0.0), (0.3, -0.2, -0.5, 0.8, 0.1),
                                                (-1.0, 0.5, 2.0, -1.5, 0.0)):
        u_p = scope["control"](z_w, zdot_w, z_winch, zdot_winch, r=r)
        expected = module(torch.tensor([[z_w - r, zdot_w, z_winch, zdot_winch]])).item()
        assert isinstance(u_p, float) and abs(u_p - expected) <= ATOL and abs(u_p) <= 10.0
