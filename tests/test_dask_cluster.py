"""A campaign on a real dask.distributed cluster (scheduler and worker processes on loopback)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pytest
from distributed import Client, LocalCluster

from tests.conftest import DECKS

pytestmark = pytest.mark.liggghts


def test_campaign_runs_on_dask_workers(tmp_path: Path, cli) -> None:
    (tmp_path / "fall.in.j2").write_text((DECKS / "fall.in.j2").read_text())
    spec = tmp_path / "spec.yaml"
    spec.write_text((DECKS / "fall.yaml").read_text())
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster, Client(cluster) as client:
        worker_pids = set(client.run(lambda: __import__("os").getpid()).values())
        done = cli("run", str(spec), "--out", str(tmp_path / "out"), "--scheduler",
                   cluster.scheduler_address, "--no-progress")
    assert done.returncode == 0, done.stderr
    ledger = pd.read_csv(tmp_path / "out" / "ledger.csv")
    assert list(ledger["status"]) == ["ok", "ok"]
    executed_by = {int(json.loads((Path(d) / "result.json").read_text())["executed_by"]
                       .rsplit(":", 1)[1]) for d in ledger["run_dir"]}
    assert executed_by <= worker_pids


def test_unreachable_scheduler_is_a_one_line_error(tmp_path: Path, cli) -> None:
    (tmp_path / "fall.in.j2").write_text((DECKS / "fall.in.j2").read_text())
    spec = tmp_path / "spec.yaml"
    spec.write_text((DECKS / "fall.yaml").read_text())
    done = cli("run", str(spec), "--out", str(tmp_path / "out"), "--scheduler",
               "tcp://127.0.0.1:9", "--no-progress")
    assert done.returncode == 2
    assert done.stderr.strip().startswith("ricecal: error: --scheduler tcp://127.0.0.1:9: "
                                          "cannot connect")
