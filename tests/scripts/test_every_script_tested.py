"""Every file in scripts/ is named by a test (a file under tests/ other than this one) in a
line that is not a comment, so that a script nobody runs cannot creep back in. A script
that is only a helper of others is named by the test of the scripts that use it. The
exceptions are listed, each with the reason nothing in make test runs it."""

import os

import pytest


def read_test_files(source_dir):
    """The text of every file under tests/ but this one (binary files skipped)."""
    here = os.path.abspath(__file__)
    texts = {}
    for folder, _, names in os.walk(os.path.join(source_dir, "tests")):
        for name in names:
            path = os.path.join(folder, name)
            if os.path.abspath(path) == here or "__pycache__" in path:
                continue
            try:
                with open(path, encoding="utf-8") as f:
                    texts[path] = f.read()
            except (UnicodeDecodeError, OSError):
                continue
    return texts


# Scripts no test runs, and why.
NOT_RUN_BY_TESTS = {
    "install-deps.sh": "every `make` runs it (the deps target), so CI's `make test` on a "
                       "fresh machine does",
    "fuzz.sh": "it builds the libFuzzer harnesses with clang and fuzzes for minutes "
               "(docs/fuzzing.md); the findings it made run in make test as regressions",
}


def code_lines(text):
    """The text without its comment lines (#, //)."""
    return "\n".join(line for line in text.splitlines()
                     if not line.lstrip().startswith(("#", "//")))


def untested(scripts_dir, texts, exceptions=NOT_RUN_BY_TESTS):
    code = [code_lines(text) for text in texts.values()]
    return [name for name in sorted(os.listdir(scripts_dir))
            if os.path.isfile(os.path.join(scripts_dir, name)) and name not in exceptions
            and not any(name in text for text in code)]


@pytest.fixture(scope="module")
def texts(source_dir):
    return read_test_files(source_dir)


def test_every_script_is_named_by_a_test(source_dir, texts):
    missing = untested(os.path.join(source_dir, "scripts"), texts)
    assert not missing, f"scripts run by no test: {', '.join(missing)}"


def test_a_script_no_test_names_is_found(tmp_path, texts):
    # The check itself can fail: a new script beside a tested one is reported, the tested
    # one is not.
    (tmp_path / "plot_coverage.py").write_text("")
    (tmp_path / "no_test_runs_this_one.sh").write_text("")
    assert untested(tmp_path, texts) == ["no_test_runs_this_one.sh"]


def test_a_script_named_only_in_a_comment_is_found(tmp_path):
    (tmp_path / "commented.sh").write_text("")
    texts = {"t.sh": "# commented.sh is mentioned here only\necho nothing\n"}
    assert untested(tmp_path, texts) == ["commented.sh"]


def test_every_exception_is_a_script(source_dir):
    scripts = set(os.listdir(os.path.join(source_dir, "scripts")))
    assert set(NOT_RUN_BY_TESTS) <= scripts
