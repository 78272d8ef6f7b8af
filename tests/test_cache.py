"""The user cache (clasp_cli/cache.py) gives what building gives: the same value on a hit, a fresh build on
a changed input, a damaged entry or an unwritable folder, and nothing kept of a build that fails."""

from __future__ import annotations

import os
import pickle

import pytest

from clasp_cli import cache
from clasp_cli.dsl.diagnostics import DslError


@pytest.fixture
def folder(tmp_path, monkeypatch):
    monkeypatch.setenv("CLASP_CACHE_DIR", str(tmp_path / "cache"))
    return tmp_path / "cache"


def counting(value):
    calls = []

    def build():
        calls.append(1)
        return value

    return build, calls


def test_a_hit_returns_the_stored_value_without_building(folder):
    build, calls = counting({"a": [1, 2]})
    assert cache.cached("thing", "k1", build) == {"a": [1, 2]}
    assert cache.cached("thing", "k1", build) == {"a": [1, 2]}
    assert len(calls) == 1
    assert [p.name for p in folder.iterdir()] == ["thing.pickle"]
    assert oct(folder.stat().st_mode & 0o777) == "0o700"


def test_another_key_builds_again_and_replaces_the_entry(folder):
    cache.cached("thing", "k1", lambda: 1)
    assert cache.cached("thing", "k2", lambda: 2) == 2
    assert cache.cached("thing", "k2", lambda: 3) == 2
    assert [p.name for p in folder.iterdir()] == ["thing.pickle"]


@pytest.mark.parametrize("damage", [b"", b"k1\n", b"k1\nnot a pickle", b"\x80\x04garbage"])
def test_a_damaged_entry_is_built_again(folder, damage):
    folder.mkdir()
    (folder / "thing.pickle").write_bytes(damage)
    assert cache.cached("thing", "k1", lambda: "fresh") == "fresh"
    assert cache.cached("thing", "k1", lambda: "other") == "fresh"


def test_an_unwritable_folder_or_an_unpicklable_value_still_gives_the_value(tmp_path, monkeypatch):
    (tmp_path / "a-file").write_text("")
    monkeypatch.setenv("CLASP_CACHE_DIR", str(tmp_path / "a-file" / "cache"))
    assert cache.cached("thing", "k", lambda: 5) == 5
    monkeypatch.setenv("CLASP_CACHE_DIR", str(tmp_path / "ok"))
    value = lambda: None  # noqa: E731 - a lambda does not pickle
    assert cache.cached("thing", "k", lambda: value) is value
    assert list((tmp_path / "ok").glob("*.pickle")) == []
    assert list((tmp_path / "ok").glob(".*")) == []  # no temporary file left behind


def test_an_empty_folder_setting_turns_the_cache_off(tmp_path, monkeypatch):
    monkeypatch.setenv("CLASP_CACHE_DIR", "")
    monkeypatch.chdir(tmp_path)
    build, calls = counting(7)
    assert cache.cached("thing", "k", build) == cache.cached("thing", "k", build) == 7
    assert len(calls) == 2 and list(tmp_path.iterdir()) == []


def test_the_default_folder_follows_xdg(monkeypatch, tmp_path):
    monkeypatch.delenv("CLASP_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert cache.cache_dir() == tmp_path / "clasp"


def test_a_failing_build_keeps_nothing(folder):
    def broken():
        raise DslError([])

    with pytest.raises(DslError):
        cache.cached("thing", "k", broken)
    assert not (folder / "thing.pickle").exists()


def test_the_entry_is_the_key_line_then_the_pickle(folder):
    cache.cached("thing", "abc", lambda: [1])
    key, _, data = (folder / "thing.pickle").read_bytes().partition(b"\n")
    assert key == b"abc" and pickle.loads(data) == [1]


def test_files_key_follows_names_contents_and_folders(tmp_path):
    (tmp_path / "a.yaml").write_text("x: 1\n")
    first = cache.files_key([tmp_path])
    assert cache.files_key([tmp_path]) == first
    (tmp_path / "a.yaml").write_text("x: 2\n")  # same size, new content
    second = cache.files_key([tmp_path])
    (tmp_path / "b.yaml").write_text("")
    third = cache.files_key([tmp_path])
    (tmp_path / "notes.txt").write_text("not a task")
    assert len({first, second, third}) == 3 and cache.files_key([tmp_path]) == third
    assert cache.files_key([tmp_path, tmp_path / "missing"]) != third


def test_files_key_never_opens_a_fifo(tmp_path):
    os.mkfifo(tmp_path / "pipe.yaml")  # opening it would block until a writer came
    assert cache.files_key([tmp_path]) != cache.files_key([])


def test_digest_separates_its_parts():
    assert cache.digest("ab", "c") != cache.digest("a", "bc")


def _tasks_from_the_cache(monkeypatch):
    from clasp_cli.dsl.primitive_spec import default_primitives
    from clasp_cli.dsl.task_library import default_tasks

    default_tasks.cache_clear()
    default_primitives.cache_clear()
    try:
        return default_tasks()
    finally:
        default_tasks.cache_clear()
        default_primitives.cache_clear()


def test_the_task_library_from_the_cache_is_the_one_built(folder, monkeypatch):
    from clasp_cli.dsl.task_library import TaskLibrary
    from clasp_cli.paths import task_dirs

    built = TaskLibrary.from_dirs(task_dirs())
    stored = _tasks_from_the_cache(monkeypatch)  # builds and stores
    loaded = _tasks_from_the_cache(monkeypatch)  # reads the entry
    assert (folder / "tasks.pickle").exists() and (folder / "primitives.pickle").exists()
    for library in (stored, loaded):
        assert library.ids() == built.ids() and library.warnings == built.warnings
        for task_id in built.ids():
            a, b = built[task_id], library[task_id]
            assert a.task == b.task and a.example == b.example and a.path == b.path
            assert a.task.model_dump(mode="json") == b.task.model_dump(mode="json")
            assert [s._span for s in a.example.steps] == [s._span for s in b.example.steps]


def test_a_task_file_edited_or_broken_is_read_again(folder, tmp_path, monkeypatch):
    from clasp_cli.commands.tasks import skeleton

    mine = tmp_path / "mine"
    mine.mkdir()
    path = mine / "fold-towel-mine.yaml"
    path.write_text(skeleton("fold-towel-mine", "fold", "towel"))
    monkeypatch.setenv("CLASP_TASK_PATH", str(mine))
    assert _tasks_from_the_cache(monkeypatch)["fold-towel-mine"].task.split == "unseen"
    path.write_text(path.read_text().replace("split: unseen", "split: seen"))
    assert _tasks_from_the_cache(monkeypatch)["fold-towel-mine"].task.split == "seen"
    path.write_text(path.read_text().replace("family: fold", "family: folding"))
    for _ in range(2):  # a broken library raises every time: nothing of it was kept
        with pytest.raises(DslError):
            _tasks_from_the_cache(monkeypatch)
    monkeypatch.setenv("CLASP_TASK_PATH", str(tmp_path / "nowhere"))
    assert any("nowhere" in w for w in _tasks_from_the_cache(monkeypatch).warnings)


PLANS = [
    '# fold it\ngarment towel\ngrasp("top left", "bottom left")\nmoveto("top right", "bottom right")\n'
    "release()\n",
    'garment towel\ngrasp(between("top left", "top right", 0.5))\nrotate(90)\nmoveto(hanger)\n',
    'garment towel\ngrasp("top left"\n',
    "garment towel\ngrasp(top left)\n",
    'garment towel\ngrasp("a",, )\n',
    "garment towel\ngrasp(1e999)\n",
]


@pytest.mark.parametrize("text", PLANS)
def test_the_grammar_from_the_cache_parses_as_the_one_built(folder, text):
    from clasp_cli.dsl import plan_text

    def outcome():
        plan_text._parser.cache_clear()
        try:
            plan = plan_text.parse_plan_text(text, "p.clasp")
            return "plan", plan, [s._span for s in plan.steps]
        except DslError as exc:
            return "error", [d.render() for d in exc.diagnostics]
        finally:
            plan_text._parser.cache_clear()

    built = outcome()
    assert (folder / "plan-grammar.pickle").exists()
    assert outcome() == built


def test_schemas_from_the_cache_are_the_ones_generated(folder):
    from clasp_cli.dsl import schema

    generated = {
        "plan": schema.plan_yaml_schema(),
        "task": schema.task_schema(),
        "primitive": schema.primitive_schema(),
        "keypoints": schema._keypoints_schema(),
        "plan-model": schema._plan_model_schema(),
    }
    for kind, expected in generated.items():
        assert schema.SCHEMAS[kind]() == expected  # generated and stored
        assert (folder / f"schema-{kind}.pickle").exists()
        assert schema.SCHEMAS[kind]() == expected  # read back
