"""The litellm backends end to end against a real chat-completions server on 127.0.0.1 (no internet, no key):
every grasp ends answered or recorded as failed with its reason, faults are retried, bad JSON gets one repair,
answers are cached, and a rerun resumes."""

from __future__ import annotations

import json

import pytest

pytest.importorskip("litellm")

from omnidex_core.dataset import DatasetStore
from omnidex_core.reasoner import REASONING_TABLE, ResponseCache, make_backend, reason_dataset

from .chat_server import ChatServer
from .conftest import write_dataset


@pytest.fixture
def server():
    with ChatServer(sleep_s=1.5) as s:
        yield s


def _backend(server, **kw):
    return make_backend("openai_compatible", model="test-model", api_base=server.base_url, timeout_s=0.5,
                        backoff_s=0.01, backoff_max_s=0.02, max_retries=2, **kw)


def _table(root, table=REASONING_TABLE):
    return DatasetStore.open(root).to_pandas(table).sort_values("grasp_id").reset_index(drop=True)


def test_answers_through_the_server_match_and_usage_is_recorded(tmp_path, server, bench_rows, monkeypatch):
    monkeypatch.setenv("OPENAI_COMPATIBLE_API_KEY", "sk-test-secret-42")
    ds = write_dataset(tmp_path / "ds", bench_rows[:4], per_unit=2).root
    run = reason_dataset(ds, _backend(server), cache=ResponseCache(tmp_path / "cache"))
    t = _table(ds)
    assert t["error"].isna().all() and len(t) == 4
    assert len(server.requests) == 3 * 4  # interaction, taxonomy, descriptor per grasp
    assert server.requests[0]["response_format"]["type"] == "json_schema"
    assert {k.lower(): v for k, v in server.headers[0].items()}["authorization"] == "Bearer sk-test-secret-42"
    reason_dataset(ds, "offline", table="reasoning.offline")
    off = _table(ds, "reasoning.offline")
    assert t[["feix_id", "coarse", "affordance", "part"]].values.tolist() == \
        off[["feix_id", "coarse", "affordance", "part"]].values.tolist()
    usage = json.loads((ds / REASONING_TABLE / "_run.json").read_text())["usage"]
    assert usage["prompt_tokens"] == 100 * 12 and usage["completion_tokens"] == 20 * 12 and usage["requests"] == 12
    assert DatasetStore.open(ds).manifest.usage[REASONING_TABLE] == usage  # the manifest records the cost too
    for p in [*tmp_path.rglob("*.json"), *tmp_path.rglob("*.parquet")]:
        assert b"sk-test-secret-42" not in p.read_bytes()  # the key is never stored
    assert run.failed == 0


def test_faults_are_retried_repaired_or_recorded(tmp_path, server, bench_rows):
    ds = write_dataset(tmp_path / "ds", bench_rows[:4], per_unit=4).root
    # grasp 1: a 500 then a 429 (retried); grasp 2: a timeout (retried), then malformed JSON (one repair);
    # grasp 3: an answer that breaks the schema twice (failed); grasp 4: 500 three times (failed after retries)
    server.actions = ["500", "429", "ok", "ok", "ok",
                      "timeout", "malformed", "ok", "ok", "ok",
                      "schema", "schema",
                      "500", "500", "500"]
    run = reason_dataset(ds, _backend(server), cache=False)
    t = _table(ds)
    assert len(t) == 4 and run.failed == 2
    ok, bad = t[t["error"].isna()], t[t["error"].notna()]
    assert len(ok) == 2 and all(len(d) >= 3 for d in ok["descriptions"])
    reasons = sorted(bad["error"])
    assert "invalid answer after one repair request" in reasons[0] and "schema mismatch" in reasons[0]
    assert "no answer after 3 attempt(s)" in reasons[1] and "500" in reasons[1]
    assert bad["feix_id"].isna().all() and bad["coarse"].isna().all()  # nothing defaulted


def test_rerun_resumes_and_the_cache_replays_offline(tmp_path, server, bench_rows):
    ds = write_dataset(tmp_path / "ds", bench_rows[:6], per_unit=2).root
    cache = ResponseCache(tmp_path / "cache")
    first = reason_dataset(ds, _backend(server), cache=cache, limit=2)
    assert first.units_done == 1
    n = len(server.requests)
    second = reason_dataset(ds, _backend(server), cache=cache)
    assert second.units_skipped == 1 and second.units_done == 2
    assert len(server.requests) == n + 3 * 4  # only the remaining grasps were asked
    assert len(_table(ds)) == 6
    k = len(server.requests)
    replay = reason_dataset(ds, _backend(server), cache=cache, table="reasoning.replay")
    assert len(server.requests) == k and replay.usage.cached == 3 * 6  # every answer from the cache
    assert _table(ds, "reasoning.replay")["feix_id"].tolist() == _table(ds)["feix_id"].tolist()


def test_missing_key_fails_each_grasp_with_the_variable_named(tmp_path, bench_rows, monkeypatch):
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    ds = write_dataset(tmp_path / "ds", bench_rows[:2], per_unit=2).root
    run = reason_dataset(ds, make_backend("openai", model="gpt-4o-mini"), cache=False)
    t = _table(ds)
    assert run.failed == 2 and t["error"].str.contains("OPENAI_API_KEY").all()


def test_openai_compatible_needs_a_base_url():
    from omnidex_core.errors import OmniDexError

    with pytest.raises(OmniDexError, match="--api-base"):
        make_backend("openai_compatible", model="m")


def test_a_vision_model_gets_the_views_as_png_data_urls(tmp_path, server, bench_rows, monkeypatch):
    monkeypatch.setenv("OMNIDEX_CACHE", str(tmp_path / "cache"))
    from omnidex_core.reasoner.views import ViewSettings, dataset_views

    ds = write_dataset(tmp_path / "ds", bench_rows[:1], per_unit=1).root
    be = make_backend("openai_compatible", model="qwen2.5-vl-7b-instruct", api_base=server.base_url, timeout_s=5.0,
                      backoff_s=0.01)
    assert be.vision
    run = reason_dataset(ds, be, cache=False, workers=2,
                         views=dataset_views(ViewSettings(n_views=2, width=64, height=48)))
    assert run.failed == 0
    first = server.requests[0]["messages"][1]["content"]
    images = [p for p in first if p["type"] == "image_url"]
    assert len(images) == 2 and images[0]["image_url"]["url"].startswith("data:image/png;base64,")
    assert list((tmp_path / "cache" / "reasoner" / "views").rglob("*.png"))  # rendered once, cached
    text_only = make_backend("openai_compatible", model="tiny-text-model", api_base=server.base_url)
    assert not text_only.vision
    with pytest.warns(UserWarning, match="takes no images"):
        reason_dataset(ds, text_only, cache=False, table="reasoning.text")


def test_reason_cli_takes_backend_model_and_server_from_the_stack_config(tmp_path, server, bench_rows):
    from typer.testing import CliRunner

    from omnidex_core.cli.main import app

    ds = write_dataset(tmp_path / "ds", bench_rows[:2], per_unit=2).root
    cfg = tmp_path / "omnidex.toml"
    cfg.write_text(f'reasoner = "openai_compatible"\nreasoner_model = "cfg-model"\n'
                   f'reasoner_api_base = "{server.base_url}"\n')
    res = CliRunner().invoke(app, ["--config", str(cfg), "reason", str(ds), "--no-vision", "--json"])
    assert res.exit_code == 0, res.output
    assert server.requests and all(r["model"] == "cfg-model" for r in server.requests)
    t = _table(ds)
    assert set(t["backend"]) == {"openai_compatible"} and set(t["model"]) == {"cfg-model"}
    bad = tmp_path / "bad.toml"
    bad.write_text('reasoner_model = 3\n')
    res = CliRunner().invoke(app, ["--config", str(bad), "reason", str(ds)])
    assert res.exit_code == 2 and "reasoner_model" in res.output  # a bad config is an error, not a default
