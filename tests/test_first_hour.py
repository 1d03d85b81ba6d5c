"""The first hour of a new user (issue 13): every command through the real ``actowl`` console
script in a subprocess — the ask session, the one error format, status, the small refusals,
question wording on every bundled and generated scene, figures and the map's labels."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import pytest

from actowl.app.store import Store

ACTOWL = str(Path(sys.executable).parent / "actowl")
SCENE = "example-small-house"
ROOT = Path(__file__).resolve().parent.parent


def actowl(*args: str, stdin: str | None = None, cwd: Path | None = None):
    return subprocess.run([ACTOWL, *args], input=stdin, capture_output=True, text=True,
                          timeout=120, cwd=cwd)  # fmt: skip


def one_error_line(res, *needles: str) -> str:
    """The run failed with exit 2 and exactly one line ``actowl: error: ...``."""
    assert res.returncode == 2, (res.returncode, res.stdout, res.stderr)
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("actowl: error: "), res.stderr
    assert "Traceback" not in res.stderr and "│" not in res.stderr and "╭" not in res.stderr
    for needle in needles:
        assert needle in lines[0], lines[0]
    return lines[0]


FIRST_QUESTION = re.compile(r"^(\S+): (?:Who|Whose|Excuse)", re.M)


@pytest.fixture
def store(tmp_path):
    """A store with one answer: hanako says the first object asked about is hers (ball-1
    with the paper's settings)."""
    db = tmp_path / "home.sqlite"
    res = actowl("ask", SCENE, "--db", str(db), "--as", "hanako", "--preset", "paper",
                 stdin="it's mine\n")  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert FIRST_QUESTION.search(res.stdout).group(1) == "ball-1"
    return db


# -- ask ------------------------------------------------------------------------------------
def test_ask_starts_with_a_banner_and_prints_one_line_per_answer(tmp_path):
    db = tmp_path / "h.sqlite"
    res = actowl("ask", SCENE, "--db", str(db), "--as", "hanako", stdin="it's mine\ntable\nhelp\n")
    assert res.returncode == 0, res.stderr
    out = res.stdout
    banner = re.match(r"Answering as hanako\. (\d+) of 12 objects are left to ask about", out)
    assert banner is not None, out
    assert all(w in out.splitlines()[1] for w in ("skip", "undo", "table", "help", "stop"))
    before_table = out.split("Ownership")[0]
    # after the answer: what was understood and what changed, not the whole table
    assert re.search(r"Understood: \S+ is hanako's \(yours\)\.", before_table)
    changed = [line for line in before_table.splitlines() if line.startswith("Changed: ")]
    assert len(changed) == 1 and "left to ask about" in changed[0]
    assert "┃" not in before_table
    # `table` prints every object, `help` every command
    table = out.split("Ownership")[1]
    assert all(f" {oid} " in table for oid in ("cup-1", "clock-1", "plant-1", "laptop-1"))
    assert "take back the last answer" in out and "end the session" in out


def test_the_table_is_honest_about_what_is_not_known(tmp_path):
    db = tmp_path / "h.sqlite"
    # the paper's settings: the case the issue saw
    res = actowl("ask", SCENE, "--db", str(db), "--as", "hanako", "--preset", "paper", stdin="")
    assert res.returncode == 0, res.stderr
    data = json.loads(actowl("status", "--db", str(db), "--json").stdout)
    cup = next(o for o in data["objects"] if o["id"] == "cup-1")
    # before any answer: shared is the single most probable label at 0.33, but the cup is
    # owned by someone with 0.67 and the model does not know by whom
    assert cup["owner"] == "shared" and cup["probability"] < 0.5
    assert cup["verdict"] == "not sure yet" and cup["p_owned"] > 0.6
    res = actowl("status", "--db", str(db))
    row = next(line for line in res.stdout.splitlines() if " cup-1 " in line)
    assert "not sure yet" in row and "shared (" not in row
    for o in data["objects"]:
        assert (o["verdict"] == o["owner"]) == (o["probability"] >= 0.5)


def test_resume_counts_only_the_answers_in_effect(tmp_path):
    db = tmp_path / "h.sqlite"
    said = "it's mine\nno idea\nblah blah\nit's Taro's\nit's Jiro's\nundo\n"
    assert actowl("ask", SCENE, "--db", str(db), "--as", "hanako", stdin=said).returncode == 0
    with Store.open(db) as st:
        assert len([e for e in st.events() if e.kind == "answer"]) == 5
    res = actowl("ask", "--db", str(db), "--as", "hanako", stdin="stop\n")
    assert "Resuming" in res.stdout and ": 2 answers in effect." in res.stdout, res.stdout


@pytest.mark.parametrize("stdin", ["", "nobody\n"])
def test_a_piped_ask_that_ends_at_who_is_answering_makes_no_store(tmp_path, stdin):
    db = tmp_path / "h.sqlite"
    res = actowl("ask", SCENE, "--db", str(db), stdin=stdin)
    assert "Who is answering?" in res.stdout
    assert res.returncode == (2 if stdin else 0)
    assert not db.exists()


def test_an_unknown_relation_is_asked_back_without_jargon(tmp_path):
    db = tmp_path / "h.sqlite"
    res = actowl("ask", SCENE, "--db", str(db), "--as", "taro",
                 stdin="it belongs to my dad\nnobody\njiro\n")  # fmt: skip
    first = FIRST_QUESTION.search(res.stdout).group(1)
    assert res.stdout.count("Who is your dad: hanako or jiro?") == 2  # asked again after "nobody"
    assert f"Understood: {first} is jiro's." in res.stdout
    assert "evidence" not in res.stdout and "resolved" not in res.stdout


def test_not_understood_lists_the_owners_without_jargon(tmp_path):
    db = tmp_path / "h.sqlite"
    res = actowl("ask", SCENE, "--db", str(db), "--as", "taro", stdin="blah blah\n")
    assert "Sorry, I did not understand that. Who owns it: taro, hanako or jiro" in res.stdout
    assert "evidence" not in res.stdout and "(no ownership" not in res.stdout


# -- one error format -----------------------------------------------------------------------
@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (("simulate", SCENE, "--trials", "0"), "--trials"),
        (("simulate",), "Missing argument"),
        (("simulate", SCENE, "--no-such-option"), "No such option"),
        (("ask",), "--db"),
        (("experiment", "exp1", "--workers", "x"), "--workers"),
    ],
)
def test_option_errors_are_one_line(args, needle):
    one_error_line(actowl(*args), needle, "--help")


def test_a_misspelled_scene_gets_a_suggestion():
    one_error_line(actowl("simulate", "exp1-smal-house"), "did you mean exp1-small-house")


def test_yaml_and_json_errors_give_line_and_column(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\nowners: [a\nobjects: {\n", "utf-8")
    one_error_line(actowl("simulate", str(bad)), "line 3, column 8")
    bad_json = tmp_path / "bad.json"
    bad_json.write_text('{"name": "x",\n "owners": [}\n', "utf-8")
    one_error_line(actowl("simulate", str(bad_json)), "line 2, column")


def test_unknown_objects_are_named_for_the_option_or_command(store, tmp_path):
    one_error_line(actowl("plot", "--db", str(store), "--highlight", "nosuch",
                          "--out", str(tmp_path / "m.png")), "--highlight: unknown object 'nosuch'")  # fmt: skip
    one_error_line(actowl("edit", "owner", "laptop-9", "taro", "--db", str(store)),
                   "edit owner: unknown object 'laptop-9'", "did you mean laptop-1")  # fmt: skip


def test_interpret_refuses_mine_without_a_responder():
    one_error_line(actowl("interpret", SCENE, "mine"), "--responder")
    one_error_line(actowl("interpret", SCENE, "it's my father's", "--json"), "--responder")
    res = actowl("interpret", SCENE, "--responder", "hanako", "mine", "--json")
    assert json.loads(res.stdout)["owner"] == "hanako"
    # an answer that names someone needs no responder
    assert json.loads(actowl("interpret", SCENE, "Taro's", "--json").stdout)["owner"] == "taro"


def test_resolve_refuses_an_empty_instruction_and_names_both_probabilities(store):
    one_error_line(actowl("resolve", "--db", str(store), "  "), "empty")
    res = actowl("resolve", "--db", str(store), "--speaker", "hanako", "bring me my ball",
                 "--json")  # fmt: skip
    data = json.loads(res.stdout)
    status = json.loads(actowl("status", "--db", str(store), "--json").stdout)
    ball = next(o for o in status["objects"] if o["id"] == "ball-1")
    assert data["object"] == "ball-1" and data["probability"] == 1.0
    assert data["owner_probability"] == pytest.approx(ball["probabilities"]["hanako"], abs=1e-6)
    assert data["owner_probability"] < 1.0
    text = actowl("resolve", "--db", str(store), "--speaker", "hanako", "bring me my ball").stdout
    assert "share among the candidates 1.000" in text and "hanako's with probability" in text


def test_edit_move_outside_every_area_is_refused_and_nothing_is_logged(store):
    with Store.open(store) as st:
        n = st.last_seq()
    one_error_line(actowl("edit", "move", "cup-1", "--db", str(store), "--x", "100", "--y", "100"),
                   "outside every area")  # fmt: skip
    one_error_line(actowl("edit", "move", "cup-1", "--db", str(store), "--x", "-8", "--y", "2",
                          "--area", "kitchen"), "not inside the area kitchen")  # fmt: skip
    with Store.open(store) as st:
        assert st.last_seq() == n


def test_no_stale_note_for_an_object_that_was_never_answered(tmp_path):
    db = tmp_path / "h.sqlite"
    # the first question is about ball-1 (seed 0); "no idea" skips it without an answer
    res = actowl("ask", SCENE, "--db", str(db), "--as", "hanako", stdin="no idea\n")
    first = re.search(r"^(\S+): (?:Who|Whose|Excuse)", res.stdout, re.M).group(1)
    res = actowl("edit", "move", first, "--db", str(db), "--x", "6", "--y", "0",
                 "--area", "kitchen")  # fmt: skip
    assert res.returncode == 0, res.stderr
    assert "stale" not in res.stdout
    res = actowl("ask", SCENE, "--db", str(tmp_path / "g.sqlite"), "--as", "hanako",
                 stdin="it's mine\n")  # fmt: skip
    first = re.search(r"^(\S+): (?:Who|Whose|Excuse)", res.stdout, re.M).group(1)
    res = actowl("edit", "move", first, "--db", str(tmp_path / "g.sqlite"), "--x", "6",
                 "--y", "0", "--area", "kitchen")  # fmt: skip
    assert "stale" in res.stdout  # an answered object's answer is stale after the move


# -- status ---------------------------------------------------------------------------------
def test_status_reports_owner_sets_and_what_is_left(store):
    res = actowl("status", "--db", str(store), "--json")
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout)
    assert data["answers_in_effect"] == 1 and data["owner_set_mass"] == 0.9
    for o in data["objects"]:
        probs = o["probabilities"]
        ranked = sorted(probs.values(), reverse=True)
        members = o["owner_set"]
        # the smallest set in probability order holding >= 0.9, and the labels tied with
        # the last one it needs (status.owner_set)
        assert [probs[m] for m in members] == ranked[: len(members)]
        assert sum(ranked[: len(members)]) >= 0.9 - 1e-6
        k = next(k for k in range(1, len(ranked) + 1) if sum(ranked[:k]) >= 0.9 - 1e-6)
        assert all(p == pytest.approx(ranked[k - 1]) for p in ranked[k : len(members)])
    answered = [o["id"] for o in data["objects"] if o["answered"]]
    assert answered == ["ball-1"]
    assert "ball-1" not in data["left_to_ask"] and data["left_to_ask"]
    # ask agrees on how many are left
    res = actowl("ask", "--db", str(store), "--as", "hanako", stdin="stop\n")
    assert f"{len(data['left_to_ask'])} of 12 objects are left" in res.stdout
    text = actowl("status", "--db", str(store)).stdout
    assert "1 answer(s) in effect" in text and "Left to ask" in text
    one_error_line(actowl("status", "--db", str(store.parent / "none.sqlite")), "no such store")


# -- the shipped answers file ---------------------------------------------------------------
def test_the_example_answers_file_runs_as_the_readme_says():
    res = actowl("ownership", SCENE, "--answers", "examples/answers.yaml", "--json", cwd=ROOT)
    assert res.returncode == 0, res.stderr
    data = json.loads(res.stdout)
    owner = {o["id"]: o["owner"] for o in data["objects"]}
    assert owner["cup-1"] == "hanako" and owner["laptop-1"] == "taro"


# -- question wording -----------------------------------------------------------------------
NUMBER_WORDS = (
    "one two three four five six seven eight nine ten eleven twelve thirteen fourteen fifteen "
    "sixteen seventeen eighteen nineteen twenty thirty forty fifty"
).split()


def wording_problems(question: str, owners: tuple[str, ...] = ()) -> list[str]:
    """What a person would not say in a question (owners' names are said as they are)."""
    from actowl.language.rules import PLURAL_NOUNS

    for name in sorted(owners, key=len, reverse=True):
        question = re.sub(rf"\b{re.escape(name)}\b", "Name", question, flags=re.I)
    problems = []
    words = re.findall(r"[A-Za-z'-]+", question.lower())
    if re.search(r"\d", question):
        problems.append("digits")
    if any(w in NUMBER_WORDS for w in words):
        problems.append("a numbered place")
    if "bay" in words or "/" in question or "_" in question:
        problems.append("a name from the map file")
    if re.search(r"\ba [aeiou]", question.lower()) or re.search(r"\ban [^aeiou\s]", question):
        problems.append("a/an")
    for noun in PLURAL_NOUNS:
        if re.search(rf"\b(?:a|an) (?:\w+ )*{noun}\b", question.lower()):
            problems.append(f"a {noun}")
        if re.search(rf"\b{noun} (?:is this|belong|does)\b", question.lower()) or re.search(
            rf"\b(?:does|is) the (?:[\w-]+ )*{noun}\b", question.lower()
        ):
            problems.append(f"{noun} is")
    if "  " in question or " ," in question or "the the" in question.lower():
        problems.append("spacing")
    if not question.endswith("?"):
        problems.append("no question mark")
    return problems


def _scenes(tmp_path):
    from actowl.scenes.bundled import bundled_scenes
    from actowl.scenes.scene import load_scene

    out = [load_scene(p) for p in bundled_scenes().values()]
    for kind in ("household", "laboratory"):
        for seed, owners, objects in ((1, 5, 60), (2, 9, 40), (3, 3, 20), (4, 12, 80)):
            path = tmp_path / f"{kind}-{seed}.yaml"
            res = actowl("generate", str(path), "--kind", kind, "--owners", str(owners),
                         "--objects", str(objects), "--seed", str(seed))  # fmt: skip
            assert res.returncode == 0, res.stderr
            out.append(load_scene(path))
    return out


def test_questions_read_as_a_person_would_say_them(tmp_path):
    from actowl.language.base import SceneContext
    from actowl.language.rules import RulesBackend

    rules = RulesBackend()
    bad = []
    asked = 0
    for scene in _scenes(tmp_path):
        truth = scene.ground_truth()
        for known in ({}, {o: truth[o] for o in list(truth)[::3]}):
            ctx = SceneContext(scene, known)
            for obj in scene.objects:
                q = rules.question(obj.id, ctx)
                problems = wording_problems(q, scene.owners)
                if problems:
                    bad.append((scene.name, q, problems))
                asked += 1
    assert asked > 900 and bad == []


@pytest.mark.parametrize(
    ("question", "problem"),
    [("Who owns the cup near chair seven?", "a numbered place"),
     ("Who owns the cup in the living room north bay?", "a name from the map file"),
     ("Who owns a glasses?", "a glasses"),
     ("Excuse me, whose small glasses is this?", "glasses is"),
     ("Who does the blue glasses belong to?", "glasses is"),
     ("Who owns the cup at living room one?", "a numbered place")],
)  # fmt: skip
def test_the_wording_check_catches_what_the_issue_saw(question, problem):
    assert problem in wording_problems(question)


def test_resolve_messages_use_articles_for_plural_nouns(tmp_path):
    from actowl.app.resolve import resolve_instruction
    from actowl.scenes.bundled import bundled_scene_path
    from actowl.scenes.scene import load_scene

    scene = load_scene(bundled_scene_path(SCENE))
    beliefs = {o.id: {"taro": 0.9, "hanako": 0.05, "jiro": 0.03, "shared": 0.02}
               for o in scene.objects}  # fmt: skip
    r = resolve_instruction(scene, beliefs, "hanako", "bring me my glasses")
    assert r.clarification is not None and "any glasses that are hanako's" in r.clarification
    r = resolve_instruction(scene, beliefs, "hanako", "bring me the umbrella")
    assert r.clarification == "I cannot find an umbrella here. Which object do you mean?"


# -- figures --------------------------------------------------------------------------------
def test_figures_keep_bands_in_range_markers_on_steps_and_a_true_ig_label():
    import matplotlib.pyplot as plt

    from actowl.experiments.figures import QUESTION_LABEL, STEP_LABEL, figure

    summary = {
        v: [{"step": t, "ari_mean": m, "ari_std": 0.2, "ig_mean": 0.5, "ig_std": 0.6}
            for t, m in zip(range(-1, 5), (0.1, 0.4, 0.8, 0.95, 1.0, 1.0))]
        for v in ("actowl", "random", "no-llm")
    }  # fmt: skip
    fig = figure(summary, ["actowl", "random", "no-llm"], "ari", "ARI", "t",
                 bounds=(-0.5, 1.0))  # fmt: skip
    ax = fig.axes[0]
    for line in ax.get_lines():
        assert list(line.get_xdata()) == list(range(-1, 5))  # no sideways offsets
    for band in ax.collections:
        ys = [y for path in band.get_paths() for _, y in path.vertices]
        assert max(ys) <= 1.0 + 1e-12 and min(ys) >= -0.5 - 1e-12
    assert ax.get_xlabel() == STEP_LABEL
    plt.close(fig)
    fig = figure(summary, ["actowl"], "ig", "IG", "t", min_step=1, bounds=(0.0, float("inf")))
    ax = fig.axes[0]
    assert list(ax.get_lines()[0].get_xdata()) == [1, 2, 3, 4]
    assert ax.get_xlabel() == QUESTION_LABEL and "−1" not in ax.get_xlabel()
    ys = [y for path in ax.collections[0].get_paths() for _, y in path.vertices]
    assert min(ys) >= 0.0
    plt.close(fig)


def test_the_report_gives_one_mean_ari_per_method_and_experiment():
    from actowl.experiments.report import evaluate_claims

    def rows(last, values):
        return [{"step": t, "ari_mean": values[min(t, len(values) - 1)] if t >= 0 else 0.0,
                 "ari_std": 0.0, "accuracy_mean": 1.0} for t in range(-1, last + 1)]  # fmt: skip

    summary = {v: rows(12 if v == "no-llm" else 9, [0.5, 0.8, 0.9, 1.0]) for v in
               ("actowl", "ig-min", "random", "no-llm", "llm-only", "color-only",
                "position-only", "attribute-only")}  # fmt: skip
    exp = {"summary": summary, "paper_convergence_step": 9, "trials": 1,
           "efficiency": {"ari": {v: {"≥0.9": {"stay_mean": 3.0, "stay_never": 0}}
                                  for v in summary}}}  # fmt: skip
    found = [re.search(r"ActOwL (\d\.\d{3})", c.evidence)
             for c in evaluate_claims({"experiments": {"exp1": exp}})]  # fmt: skip
    values = [m.group(1) for m in found if m is not None]
    # ActOwL stops after 9 steps, No-LLM after 12: every row uses the same T
    assert len(values) >= 3 and len(set(values)) == 1


# -- the map's labels (actowl plot) ---------------------------------------------------------
def test_plot_labels_do_not_overlap_and_stay_on_the_map(tmp_path):
    from actowl.app.mapplot import map_figure
    from actowl.scenes.scene import load_scene

    path = tmp_path / "home.yaml"
    assert actowl("generate", str(path), "--owners", "5", "--objects", "60",
                  "--seed", "1").returncode == 0  # fmt: skip
    for scene in (
        load_scene(path),
        load_scene(ROOT / "src/actowl/data/scenes/exp3-laboratory.yaml"),
    ):
        beliefs = {o.id: {"shared": 1.0} for o in scene.objects}
        fig = map_figure(scene, beliefs)
        renderer = fig.canvas.get_renderer()
        ax = fig.axes[0]
        frame = ax.get_window_extent(renderer)
        labels = [(t.get_gid(), t.get_window_extent(renderer)) for t in ax.texts
                  if (t.get_gid() or "").endswith(tuple(scene.object_ids))
                  or (t.get_gid() or "").startswith("furniture-label:")]  # fmt: skip
        assert len(labels) == len(scene.objects) + len(scene.furniture)
        clashes = [(a, b) for i, (a, ba) in enumerate(labels) for b, bb in labels[i + 1 :]
                   if ba.overlaps(bb)]  # fmt: skip
        assert clashes == []
        outside = [g for g, b in labels if b.x0 < frame.x0 - 0.5 or b.x1 > frame.x1 + 0.5
                   or b.y0 < frame.y0 - 0.5 or b.y1 > frame.y1 + 0.5]  # fmt: skip
        assert outside == []
        import matplotlib.pyplot as plt

        plt.close(fig)


# -- experiment: progress on any stream, and the time it took --------------------------------
def test_experiment_reports_progress_and_its_times_without_a_terminal(tmp_path):
    res = actowl("experiment", "exp1", "--trials", "2", "--methods", "actowl,random",
                 "--out", str(tmp_path / "r"))  # fmt: skip
    assert res.returncode == 0, res.stderr
    lines = res.stderr.splitlines()
    assert "actowl: 4 trials to run" in lines
    progress = [line for line in lines if re.match(r"actowl: \d/4 trials \(exp1 \w+\)", line)]
    assert len(progress) == 4 and progress[-1].startswith("actowl: 4/4 trials")
    assert all("elapsed" in line and "left" in line for line in progress)
    assert re.search(r"^report: .*report\.md \(\d+\.\d s wall, \d+\.\d CPU-s\)$", res.stdout, re.M)
