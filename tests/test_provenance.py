"""A study's folder record: runs made with other settings or from changed inputs are refused,
and a folder with no finished run is claimed afresh."""

import json

import pytest

from cobot_drake.provenance import FolderError, claim_runs


def _finish_a_run(out):
    run = out / "runs" / "reactive" / "scenario_000"
    run.mkdir(parents=True)
    (run / "summary.json").write_text("{}\n")


def test_a_folder_with_finished_runs_refuses_other_settings_and_changed_inputs(tmp_path):
    record = {"inputs": {"models/timing.yaml": "aaa"}, "version": "1", "commit": "c"}
    assert claim_runs(tmp_path, "experiment.json", {"tasks": 2}, record, False) is None
    _finish_a_run(tmp_path)
    with pytest.raises(FolderError, match="other settings.*tasks 2 there, 3 here"):
        claim_runs(tmp_path, "experiment.json", {"tasks": 3}, record, False)
    changed = {**record, "inputs": {"models/timing.yaml": "bbb"}}
    with pytest.raises(FolderError, match="models/timing.yaml changed"):
        claim_runs(tmp_path, "experiment.json", {"tasks": 2}, changed, False)
    assert "changed" in claim_runs(tmp_path, "experiment.json", {"tasks": 2}, changed, True)
    assert not (tmp_path / "runs").exists()  # redone


def test_a_folder_whose_study_failed_before_any_run_ended_is_claimed_afresh(tmp_path):
    """A study that stopped on a bad model file leaves its record but no run: once the file is
    fixed (another hash) or the settings change, the folder is simply claimed again."""
    record = {"inputs": {"models/human_normal.yaml": "bad"}, "version": "1", "commit": "c"}
    claim_runs(tmp_path, "experiment.json", {"tasks": 2}, record, False)
    (tmp_path / "runs" / "reactive").mkdir(parents=True)  # made, but nothing in it finished
    fixed = {**record, "inputs": {"models/human_normal.yaml": "good"}}
    assert claim_runs(tmp_path, "experiment.json", {"tasks": 3}, fixed, False) is None
    assert json.loads((tmp_path / "experiment.json").read_text()) == {"tasks": 3, "provenance": fixed}


def test_a_folder_of_runs_without_a_record_is_judged_by_the_runs_own_records(tmp_path):
    """Runs left without the folder's record file (as the Python API left them before it claimed
    its folders) are reused only if each run's own record matches; a file only one run's condition
    reads (its robot's POMDPX) is not a difference."""
    record = {"inputs": {"models/timing.yaml": "aaa"}, "version": "1", "commit": "c"}
    run = tmp_path / "runs" / "authors_proactive" / "scenario_000"
    run.mkdir(parents=True)
    (run / "summary.json").write_text(json.dumps({"provenance": {**record, "inputs": {
        **record["inputs"], "robot_model:proactive.pomdpx": "ppp"}}}))
    assert claim_runs(tmp_path, "experiment.json", {"tasks": 2}, record, False) is None
    (tmp_path / "experiment.json").unlink()
    newer = {**record, "commit": "d"}
    with pytest.raises(FolderError, match="without a record.*commit changed since the run "
                                          "runs/authors_proactive/scenario_000 was made"):
        claim_runs(tmp_path, "experiment.json", {"tasks": 2}, newer, False)
    assert not (tmp_path / "experiment.json").exists()  # refused: nothing claimed
    assert "commit changed" in claim_runs(tmp_path, "experiment.json", {"tasks": 2}, newer, True)
    assert not (tmp_path / "runs").exists()  # redone
