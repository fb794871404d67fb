"""docs/reproduction.md answers first and says what the code and the other docs say (issue 35).

- The doc opens with one verdict table, a row per claim of ``qdframe_hexapod.study.thesis.CLAIMS`` (the
  claims the DLLM report's first screen reads too), with the claim's key, section and thesis value
  as thesis.py has them, and a verdict of one of ``VERDICT_FORMS``.
- Where the docs once disagreed with each other (run times, the swing-height study, MCTS alone,
  the layer-1 recipe, the emitter study's timestep, the engine of the results, the free-yaw
  baseline seed by seed), each number is checked against its second source: the other doc, a
  recipe, or the per-seed table it was computed from.
- The statistics claim no more than they show: p at the floor of its design is marked, the
  ablation summary and the between-repertoire tests are recomputed from the figures they come
  from, and the phrases that overstated them are gone.
- The three reproduction docs pass tests/test_docs.py's checks (files, Python names, commands
  and options), and their links and anchors resolve.
"""

import re
import statistics
from pathlib import Path

import numpy as np
import pytest
import yaml
from scipy import stats

from qdframe_hexapod.study.thesis import CLAIMS, VERDICT_FORMS

REPO = Path(__file__).resolve().parents[1]
DOCS = REPO / "docs"
MAIN, DETAILS, BEYOND = "docs/reproduction.md", "docs/reproduction-details.md", "docs/beyond-the-thesis.md"
REPRODUCTION = (MAIN, DETAILS, BEYOND)
FIRST_SCREEN = 15  # the verdict table's header is within the doc's first lines, after a short preamble


def read(doc: str) -> str:
    return (REPO / doc).read_text()


def flat(doc: str) -> str:
    """The doc with every run of white space one space: phrases are found across line breaks."""
    return re.sub(r"\s+", " ", read(doc))


def cells(line: str) -> list[str]:
    return [c.strip() for c in line.strip().strip("|").split("|")]


def tables(doc: str) -> list[tuple[int, list[str], list[list[str]]]]:
    """(line number of the header, header cells, rows of cells) of every pipe table in the doc."""
    lines = read(doc).splitlines()
    out, i = [], 0
    while i < len(lines) - 1:
        if lines[i].startswith("|") and re.fullmatch(r"\|(\s*:?-+:?\s*\|)+", lines[i + 1].strip()):
            start, header, rows = i, cells(lines[i]), []
            i += 2
            while i < len(lines) and lines[i].startswith("|"):
                rows.append(cells(lines[i]))
                i += 1
            out.append((start + 1, header, rows))
        else:
            i += 1
    return out


def table(doc: str, header_start: str) -> tuple[list[str], dict[str, list[str]]]:
    """The doc's one table whose header begins with header_start: (header, first cell -> row)."""
    found = [(h, rows) for _, h, rows in tables(doc) if " | ".join(h).startswith(header_start)]
    assert len(found) == 1, f"{doc}: {len(found)} tables begin with {header_start!r}"
    header, rows = found[0]
    return header, {row[0]: row for row in rows}


def number(text: str) -> float:
    return float(re.search(r"[-+]?\d[\d,]*\.?\d*", text.replace("\u2212", "-")).group().replace(",", ""))


def pair(text: str) -> tuple[float, float]:
    """'2,587 / 1,870 (1.38 times)' -> (2587.0, 1870.0)."""
    a, b = text.split(" / ")[:2]
    return number(a), number(b)


def section(doc: str, heading: str) -> str:
    """The text under a heading, to the next heading of the same or a higher level."""
    text = read(doc)
    m = re.search(rf"^(#+) {re.escape(heading)}\n", text, re.M)
    assert m, f"{doc} has no heading {heading!r}"
    level = len(m.group(1))
    end = re.search(rf"^#{{1,{level}}} ", text[m.end():], re.M)
    return text[m.end(): m.end() + end.start() if end else len(text)]


# --- the verdict table ---------------------------------------------------------------------------
def verdict_table() -> tuple[int, list[str], list[list[str]]]:
    return tables(MAIN)[0]


def verdict_rows() -> dict[str, dict[str, str]]:
    _, header, rows = verdict_table()
    names = ["key", "section", "thesis", "ours", "run", "verdict"]
    assert len(header) == len(names) and header[0] == "key" and header[-1] == "verdict", header
    out = {}
    for row in rows:
        assert len(row) == len(names), f"a row of {len(row)} cells: {row}"
        key = re.fullmatch(r"`(\w+)`", row[0])
        assert key, f"the key column holds `key`: {row[0]!r}"
        assert key.group(1) not in out, f"two rows for {key.group(1)}"
        out[key.group(1)] = dict(zip(names, row))
    return out


def test_doc_opens_with_the_verdict_table():
    """The verdict table is the doc's first table and first screen: it starts within the first
    lines, after only a preamble (no heading or other table before it)."""
    start, header, rows = verdict_table()
    assert start <= FIRST_SCREEN, f"the verdict table starts on line {start}"
    before = read(MAIN).splitlines()[: start - 1]
    assert before[0].startswith("# ") and not any(line.startswith("#") for line in before[1:])
    assert header[0] == "key" and len(rows) == len(CLAIMS)


def test_every_claim_has_exactly_one_row():
    rows = verdict_rows()
    assert set(rows) == set(CLAIMS), (f"missing: {sorted(set(CLAIMS) - set(rows))}; "
                                      f"not claims: {sorted(set(rows) - set(CLAIMS))}")
    assert list(rows) == list(CLAIMS), "the rows follow CLAIMS's order (the thesis's)"


def test_sections_and_thesis_values_are_thesis_py():
    for key, row in verdict_rows().items():
        assert row["section"] == CLAIMS[key].section, key
        assert row["thesis"] == CLAIMS[key].thesis, key


def test_every_verdict_takes_an_allowed_form():
    """agrees / differs, explained (the experiment) / differs, unexplained / not measured (what
    will settle it); a row not measured has no number of ours."""
    for key, row in verdict_rows().items():
        verdict = row["verdict"]
        form = next((f for f in sorted(VERDICT_FORMS, key=len, reverse=True) if verdict.startswith(f)), None)
        assert form, f"{key}: {verdict!r} is none of {VERDICT_FORMS}"
        rest = verdict[len(form):]
        assert rest == "" or rest.startswith(" ("), f"{key}: {verdict!r}"
        if form in ("differs, explained", "not measured"):
            assert re.fullmatch(r" \(.{10,}\)", rest), f"{key}: {form} names its experiment: {verdict!r}"
        if form == "not measured":
            assert row["ours"] == "not measured", key
        else:
            assert re.search(r"\d", row["ours"]) or "the same" in row["ours"], f"{key}: ours holds numbers"


def test_verdict_counts_are_stated_as_the_table_has_them():
    forms = [next(f for f in sorted(VERDICT_FORMS, key=len, reverse=True) if r["verdict"].startswith(f))
             for r in verdict_rows().values()]
    stated = re.search(r"^Verdicts: (\d+) agree, (\d+) differ explained, (\d+) differ unexplained, "
                       r"(\d+) not measured \((\d+) claims\)\.$", read(MAIN), re.M)
    assert stated, "the doc states the verdict counts under the table"
    assert [int(x) for x in stated.groups()] == [forms.count(f) for f in VERDICT_FORMS] + [len(forms)]


def test_the_answer_follows_the_table_with_both_caveats():
    text = read(MAIN)
    headings = re.findall(r"^## (.+)$", text, re.M)
    assert headings[0] == "Is the hierarchy better?"
    answer = section(MAIN, "Is the hierarchy better?")
    assert "Reversed on the cells both arms fill" in answer
    assert "Level or reversed in pybullet" in answer


def test_table_cells_hold_numbers_and_short_verdicts():
    """No paragraphs in cells: every cell of the three docs' tables is a few dozen words at most."""
    for doc in REPRODUCTION:
        for line, header, rows in tables(doc):
            for row in rows:
                for cell in row:
                    assert len(cell.split()) <= 45, f"{doc}, table at line {line}: {cell[:80]!r}..."


def test_ablation_and_layer2_headers_name_generation_and_statistic():
    for doc in (MAIN, DETAILS):
        for line, header, rows in tables(doc):
            first = header[0]
            if re.search(r"median \[|medians|mean \(95", first):
                assert re.search(r"generation|gen\.", " ".join(header)) or "scenario" in first \
                    or "between" in first or "x = 0.4" in first or "walks" in first, (doc, line, first)


# --- section 2: every place says the same thing ---------------------------------------------
def test_readme_does_not_call_pybullet_the_engine_of_every_result():
    readme = read("README.md")
    assert "every\nshipped result" not in readme and "every shipped result" not in readme
    assert re.search(r"`recipes/dllm-study-mujoco.yaml`\) ran on MuJoCo at 1/300 s", readme)
    study = yaml.safe_load((REPO / "recipes" / "dllm-study-mujoco.yaml").read_text())
    arms = {s["name"]: s for s in study["stages"]}
    for arm in ("layer2", "single_layer"):
        assert "task.engine=mujoco" in arms[arm]["set"] and "task.timestep=0.0033333333333333335" in arms[arm]["set"]
    assert "MuJoCo 1/300 s" in verdict_rows()["layer2_count"]["run"]


def test_free_yaw_baseline_against_the_hierarchy_seed_by_seed():
    """The free-yaw baseline is above the hierarchy's same seed on as many seeds as the per-seed
    tables say (seed 1: -0.176 against -0.155), and no doc says "seed for seed"."""
    _, free = table(DETAILS, "single layer, seed, generation 1,000")
    _, main = table(DETAILS, "run | controllers | reach fill")
    above = 0
    for seed in range(3):
        free_fitness = pair(free[f"seed {seed}"][2])[0]
        hierarchy = pair(main[f"hierarchical, seed {seed}"][6])[1]
        assert number(free[f"seed {seed}"][3]) == hierarchy
        above += free_fitness > hierarchy
    assert above == 2
    for doc in REPRODUCTION:
        assert "seed for seed" not in read(doc) and "on each seed" not in read(doc), doc
    for doc in (MAIN, DETAILS):
        assert f"above the hierarchy's same seed on {above} of 3 seeds" in flat(doc), doc


def test_run_times_are_stated_alike():
    physics = read("docs/hexapod-physics.md")
    m = re.search(r"\*\*(\d+) min (\d+) s\*\* \(([\d,]+) s;", physics)
    assert m and int(m.group(1)) * 60 + int(m.group(2)) == number(m.group(3)), "52 min 06 s is 3,126 s"
    seed0 = f"{m.group(1)} min {m.group(2)} s"
    times = section(DETAILS, "Runs, commands and dates")
    assert f"hierarchical seed 0: {seed0} on idle cores" in times
    assert "2,587 | 84.2 % | -0.153 rad" in physics and "| hierarchical, seed 0 | 2,587 | 84.2 % | -0.153 |" in read(DETAILS)
    hours = re.search(r"elapsed times sum to ([\d.]+) hours", times).group(1)
    readme = read("README.md")
    assert f"took {hours} hours in all" in readme and "8.5 hours" not in readme
    for doc in REPRODUCTION:
        assert "47-51" not in read(doc), doc


def test_swing_height_study_is_the_same_in_both_docs():
    physics = read("docs/hexapod-physics.md")
    n = re.search(r"### Swing-height coupling study \(`benchmarks/swing_height.py`, (\d+) random controllers\)",
                  physics).group(1)
    thesis = re.search(r"^\| thesis \| 0\.4 \| ([\d.]+) cm \| [\d.]+ cm \| (\d+) % \|", physics, re.M).groups()
    swing_only = re.search(r"^\| swing-only \| 0\.4 \| ([\d.]+) cm \| [\d.]+ cm \| ([\d.]+) % \|", physics, re.M).groups()
    header, rows = table(MAIN, "x = 0.4 against x = 0")
    assert f"mean over {n} random controllers" in header[0]
    assert rows["the thesis's coupling (stance height x too)"][1:3] == [f"{thesis[0]} cm", f"{thesis[1]} %"]
    assert rows["swing-only coupling (our default)"][1:3] == [f"{swing_only[0]} cm", f"{swing_only[1]} %"]
    assert f"{thesis[0]} cm ({thesis[1]} % of the travel)" in verdict_rows()["swing_keeps_walk"]["ours"]
    commands = set(re.findall(r"swing_height\.py \d+[^`]*", physics))
    for doc in (MAIN, DETAILS):
        text = read(doc)
        assert set(re.findall(r"swing_height\.py \d+[^`]*", text)) <= commands, doc
        assert f"swing_height.py {n}`" in text and "64 %" not in text and "30 random" not in text, doc


def test_mcts_alone_is_stated_as_the_planning_doc_has_it():
    planning = read("docs/planning.md")
    arena = {}
    for side, strides, twenty in re.findall(r"^\| (?:paper-scale MuJoCo layer 2, 2,587 controllers \(0\.44 m\))? ?\| "
                                            r"([\d.]+ m) \| (\d+) \| (\d/5)", planning, re.M)[:4]:
        arena[side] = (strides, twenty)
    assert arena["3.2 m"] == ("7", "5/5")
    _, rows = table(DETAILS, "arena side (median strides across)")
    for side, (strides, twenty) in arena.items():
        row = rows[f"{side} ({strides})"]
        assert row[1].split()[0] == twenty, side
    for doc in REPRODUCTION:
        assert "any repertoire we made" not in read(doc), doc
    assert "on 5 of 5 planner seeds at 3.2 m" in flat(MAIN)


def test_layer1_has_one_source_recipe():
    stages = {}
    for name in ("dllm-study-mujoco", "dllm-paper", "hexapod-paper"):
        recipe = yaml.safe_load((REPO / "recipes" / f"{name}.yaml").read_text())
        layer1 = next(s for s in recipe["stages"] if s["name"] == "layer1")
        stages[name] = (layer1["recipe"], layer1["foreach"], layer1.get("set"))
    assert len(set(map(repr, stages.values()))) == 1, "the three recipes run the same layer-1 stage"
    for doc in REPRODUCTION:
        text = read(doc)
        assert "runs/hexapod-paper/layer1" not in text and "hexapod-paper.yaml` (its layer-1 stage" not in text
    assert "`qdframe layer1-study runs/dllm-study-mujoco/layer1/leg0`" in read(DETAILS)
    assert "`recipes/dllm-study-mujoco.yaml`'s stage `layer1`" in flat(MAIN)


def test_emitter_study_timestep_is_the_recipe_body():
    recipe = yaml.safe_load((REPO / "recipes" / "hexapod-emitters.yaml").read_text())
    sets = {s.split("=")[0]: s.split("=")[1] for stage in recipe["stages"] for s in stage.get("set", [])}
    hz = round(1 / float(sets["task.timestep"]))
    emitters = re.sub(r"\s+", " ", section(BEYOND, "Emitters on layer 2: MAP-Elites, CMA-ME and ME-MAP-Elites"))
    assert f"on MuJoCo at 1/{hz} s ({hz} Hz: the recipe's `task.timestep={sets['task.timestep']}`" in emitters
    assert "at its faithful timestep" not in emitters and "at 240 Hz. The algorithms" not in emitters
    assert "Emitters" not in read(MAIN).split("## Where the rest is")[0]


def test_mutation_rate_is_read_as_per_gene_not_quoted():
    """The thesis says "mutation rate 3%"; "per gene" is our reading, said as such."""
    for doc in REPRODUCTION:
        text = read(doc)
        assert "(the thesis's, default)" not in text, doc
        for line in text.splitlines():
            if "3 % per gene" in line and "thesis" in line:
                assert "read" in line, f"{doc}: {line[:100]}"


def test_planning_tables_say_how_the_robot_was_run():
    for doc in REPRODUCTION:
        for line, header, rows in tables(doc):
            if header[0].startswith("scenario"):
                assert re.search(r"re-placed|reset-free", header[0]), (doc, line, header[0])
    planning = read("docs/planning.md")
    for heading in ("Scenario results with the pybullet hexapod", "Scenario results with the paper-scale repertoire"):
        assert "re-placed" in section("docs/planning.md", heading).split("\n\n")[0], heading
    assert "reset-free (each controller starts from where the last one left the robot" in flat(MAIN)
    assert planning.count("re-placed") >= 2


# --- section 3: as strong as the numbers ------------------------------------------------------
OVERSTATED = ("settles", "the least energy in all", "cell for cell", "under a quarter of a", "quarter of a grid cell",
              "agrees on a 20^3 grid", "explains nothing", "nothing of the quality", "wide margin",
              "as fast as max swing", "as fast as the highest", "seed for seed", "on each seed")


@pytest.mark.parametrize("doc", REPRODUCTION)
def test_no_phrase_claims_more_than_its_statistics(doc):
    text = flat(doc)
    assert not [p for p in OVERSTATED if p in text], doc


def test_swing_only_shift_is_not_called_a_quarter_cell():
    physics = flat("docs/hexapod-physics.md")
    assert "quarter of a grid cell" not in physics and "38 % of a grid cell's shorter side" in physics


FLOORS = {"0.0079": "5 against 5", "0.1": "3 against 3", "0.036": "3 against 5", "0.031": "6 pairs",
          "0.0625": "n = 5 pairs"}


@pytest.mark.parametrize("doc", REPRODUCTION)
def test_p_at_the_floor_of_its_design_is_marked(doc):
    unmarked = []
    for m in re.finditer(r"\bp =? ?(\d\.\d+)(?![\d.])", read(doc)):
        if m.group(1) in FLOORS and not re.match(r" \(floor", read(doc)[m.end():]):
            unmarked.append(read(doc)[max(0, m.start() - 40): m.end() + 10])
    assert not unmarked, unmarked


def test_gap_interval_is_computed_from_the_per_run_table():
    _, runs = table(DETAILS, "run | controllers | reach fill")
    h = [number(runs[f"hierarchical, seed {s}"][3]) for s in range(5)]
    s = [number(runs[f"single layer, seed {s}"][3]) for s in range(5)]
    result = stats.ttest_ind(h, s, equal_var=False)
    low, high = result.confidence_interval()
    stated = f"{np.mean(h) - np.mean(s):.3f} rad, Welch 95 % interval {low:.3f} to {high:.3f}"
    assert verdict_rows()["layer2_gap"]["ours"].startswith(stated)
    assert not low <= 0.13 <= high and verdict_rows()["layer2_gap"]["verdict"].startswith("differs")


def per_seed_ablations() -> dict[str, tuple[list, list, list, list]]:
    """ablation -> (hierarchical counts, single counts, hierarchical fitness, single fitness) at
    generation 1,000, seeds 0-2, from the details' per-seed tables."""
    _, main = table(DETAILS, "run | controllers | reach fill")
    main_h = [pair(main[f"hierarchical, seed {s}"][6]) for s in range(5)]
    out = {}
    for name, header in (("fitted", "run, generation 1,000 | controllers, fitted / shared grid"),
                         ("unwrapped", "run, generation 1,000 | controllers, unwrapped / main"),
                         ("axis", "run, generation 1,000 | controllers, axis / main"),
                         ("no_near_start", "run, generation 1,000 | controllers, no rule / main")):
        _, rows = table(DETAILS, header)
        arm = {a: [rows[f"{a}, seed {s}"] for s in range(3)] for a in ("hierarchical", "single layer")}
        counts = {a: [pair(r[1])[0] for r in v] for a, v in arm.items()}
        fitness = {a: [number(r[2]) for r in v] for a, v in arm.items()}
        out[name] = (counts["hierarchical"], counts["single layer"], fitness["hierarchical"], fitness["single layer"])
    _, free = table(DETAILS, "single layer, seed, generation 1,000")
    out["servo"] = ([c for c, _ in main_h[:3]], [pair(free[f"seed {s}"][1])[0] for s in range(3)],
                    [f for _, f in main_h[:3]], [pair(free[f"seed {s}"][2])[0] for s in range(3)])
    main_s = [pair(main[f"single layer, seed {s}"][6]) for s in range(5)]
    out["main"] = ([c for c, _ in main_h], [c for c, _ in main_s], [f for _, f in main_h], [f for _, f in main_s])
    return out


def test_ablation_summary_is_computed_from_the_per_seed_tables():
    figures = per_seed_ablations()
    ratio = {k: np.array(v[1]) / np.array(v[0]) for k, v in figures.items()}
    gap = {k: np.array(v[2]) - np.array(v[3]) for k, v in figures.items()}
    _, rows = table(MAIN, "generation 1,000; medians over seeds | count ratio")
    labels = {"main": "main runs", "fitted": "grids fitted", "servo": "the baseline's yaw",
              "unwrapped": "the unwrapped", "axis": "the axis", "no_near_start": "no near-start"}

    def p(a, b):
        return stats.mannwhitneyu(a, b, alternative="two-sided", method="exact").pvalue

    for key, label in labels.items():
        row = next(r for first, r in rows.items() if first.startswith(label))
        assert number(row[1]) == round(float(np.median(ratio[key])), 2), key
        assert number(row[3]) == round(float(np.median(gap[key])), 3), key
        if key != "main":
            for column, values in ((2, ratio), (4, gap)):
                shown = f"{p(values[key], values['main']):.2g}"
                assert row[column].split(" (")[0] == shown, (key, row[column], shown)


def test_between_repertoire_tests_are_recomputed():
    """The planning tests treat the repertoire, not the run, as the unit: recomputed from the
    per-repertoire differences and the between-repertoire intervals the doc states."""
    _, rows = table(MAIN, "uneven patch, between the 5 repertoires")
    controllers = [float(x) for x in re.search(r"\(([-+\d., ]+)\)", rows["adaptive - highest swing, controllers"][1])
                   .group(1).split(", ")]
    assert statistics.mean(controllers) == pytest.approx(0.8, abs=0.01)
    assert f"p {stats.wilcoxon(controllers).pvalue:.2f}" in rows["adaptive - highest swing, controllers"][2]
    low, high = stats.ttest_1samp(controllers, 0).confidence_interval(0.90)
    assert f"90 % interval {low:.1f} to +{high:.1f}" in rows["adaptive - highest swing, controllers"][2]
    # the energy: the three negative differences are the three largest in size whatever their pairing
    energy = [1.7, 2.5, 11.4 - 14.0, -5.0, 9.1 - 17.6]
    assert f"p {stats.wilcoxon(energy).pvalue:.2f}" in rows["adaptive - highest swing, total energy"][2]
    # lowest against highest swing: Welch's t from the between-repertoire 95 % intervals (n = 5)
    se = [hw / stats.t.ppf(0.975, 4) for hw in (3.7, 3.4)]
    t = (24.4 - 13.9) / np.hypot(*se)
    df = (se[0] ** 2 + se[1] ** 2) ** 2 / (se[0] ** 4 / 4 + se[1] ** 4 / 4)
    assert f"Welch p {2 * stats.t.sf(t, df):.1g}" in rows["lowest - highest swing, controllers"][2]
    assert "24.4 ± 3.7" in read(MAIN) and "13.9 ± 3.4" in read(MAIN)


# --- the docs checks of tests/test_docs.py, and the links -------------------------------------
HEXAPOD, PLANNING = REPO / "plugins" / "hexapod", REPO / "plugins" / "planning"
FOLDERS = [REPO, REPO / "recipes", HEXAPOD, HEXAPOD / "qdframe_hexapod", HEXAPOD / "benchmarks", PLANNING,
           PLANNING / "qdframe_planning", PLANNING / "benchmarks"]


@pytest.fixture
def docs_checks(monkeypatch):
    import test_docs

    for doc in REPRODUCTION:
        monkeypatch.setitem(test_docs.DOCS, doc, (FOLDERS, ["qdframe_hexapod", "qdframe_planning", "qdframe"]))
    return test_docs


@pytest.mark.parametrize("doc", REPRODUCTION)
def test_named_files_and_python_names_exist(doc, docs_checks):
    docs_checks.test_named_files_exist(doc)
    docs_checks.test_named_python_objects_exist(doc)


@pytest.mark.parametrize("doc", REPRODUCTION)
def test_named_commands_options_and_scripts_are_real(doc, docs_checks, capsys):
    from qdframe.cli import main

    for command in docs_checks.commands(doc):
        words = command.split()
        for i, word in enumerate(words[:-1]):
            if word == "qdframe":
                with pytest.raises(SystemExit):
                    main([words[i + 1], "--help"])
                usage = capsys.readouterr().out
                for option in re.findall(r"(?<![\w-])(--[a-z][\w-]*)", " ".join(words[i + 2:])):
                    assert re.search(rf"{option}\b", usage), f"{doc}: qdframe {words[i + 1]} {option}"
    for path, args in docs_checks.script_calls(doc):
        docs_checks.test_named_script_options_are_real(doc, path, args)
    for path in re.findall(r"`(?:python )?((?:plugins|benchmarks)/[\w/]+\.py)", read(doc)):
        assert (REPO / path).exists(), f"{doc}: {path}"


def slug(heading: str) -> str:
    """GitHub's anchor of a heading."""
    text = heading.strip().lower().replace("`", "")
    return re.sub(r"[^\w\- ]", "", text).replace(" ", "-")


@pytest.mark.parametrize("doc", REPRODUCTION)
def test_links_and_anchors_resolve(doc):
    for target in re.findall(r"\]\(([^)\s]+)\)", read(doc)):
        if target.startswith(("http://", "https://")):
            continue
        path, _, anchor = target.partition("#")
        file = (REPO / doc).parent / path if path else REPO / doc
        assert file.exists(), f"{doc}: {target}"
        if anchor and file.suffix == ".md":
            anchors = {slug(h) for h in re.findall(r"^#+ (.+)$", file.read_text(), re.M)}
            assert anchor in anchors, f"{doc}: {target} (anchors: {sorted(anchors)[:8]} ...)"


def test_the_three_docs_link_each_other():
    for doc in REPRODUCTION:
        others = {Path(d).name for d in REPRODUCTION} - {Path(doc).name}
        assert all(f"]({name}" in read(doc) for name in others), doc
