import base64
import json
import re

import pytest
from PIL import Image

from clothlab.analysis.paper_d import CNN_TABLE, SIGNALS, SVM_TABLE
from clothlab.analysis.report import (
    REPORT_FILES,
    ReportError,
    read_results,
    validate_results,
    write_textile_report,
)
from clothlab.errors import ClothlabError
from clothlab.textile.datasets import DATASETS

TARGETS = ("material", "construction")


def _png(path, colour):
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.new("RGB", (8, 6), colour).save(path)
    return path


def _acc(k: int) -> dict:
    """Distinct, recognisable numbers: mean 0.5k..., std small."""
    return {"mean": round(0.40 + 0.0071 * k, 4), "std": round(0.01 + 0.0013 * k, 4)}


def _results(tmp_path, cnn_override=None) -> dict:
    figs = tmp_path / "report" / "figs"
    svm = []
    k = 0
    for ds in ("active-pull", "active-twist", "pull"):
        rows = []
        for signal in SIGNALS:
            rows.append({"signal": signal, "material": _acc(k), "construction": _acc(k + 1)})
            k += 2
        # Construction above material, pull above twist, on the all row.
        bump = 0.2 if ds != "active-twist" else 0.1
        rows[-1] = {
            "signal": "all",
            "material": {"mean": 0.5 + bump, "std": 0.02},
            "construction": {"mean": 0.7 + bump, "std": 0.03},
        }
        svm.append({"dataset": ds, "rows": rows, "train_seconds": 1.5})
    cnn = []
    for i, ds in enumerate(DATASETS):
        for target in TARGETS:
            paper = CNN_TABLE[ds].of(target) / 100
            mean = (cnn_override or {}).get((ds, target), max(paper - 0.0123, 0.0))
            classes = (
                ["wool", "polyester", "cotton"] if target == "material" else ["woven", "knitted"]
            )
            n = len(classes)
            conf = [[10 + i if r == c else 1 for c in range(n)] for r in range(n)]
            cnn.append(
                {
                    "dataset": ds,
                    "target": target,
                    "mean": mean,
                    "std": 0.0234,
                    "per_split": [mean, mean],
                    "confusion": conf,
                    "classes": classes,
                    "train_seconds": 12.25 + i,
                }
            )
    return {
        "svm": svm,
        "cnn": cnn,
        "gradcam": [
            {
                "dataset": "pull",
                "target": "construction",
                "images": [str(_png(figs / "gc-woven.png", "red")), "figs/gc-knitted.png"],
                "table": {
                    "channels": ["active.Fz", "passive.Fz"],
                    "classes": ["woven", "knitted"],
                    "importance": [[0.91, 0.37], [0.12, 0.58]],
                    "counts": [40, 40],
                },
            }
        ],
        "tsne": [
            {"dataset": "D^pull", "colour_by": c, "image": f"figs/tsne-{c}.png"} for c in TARGETS
        ],
        "confusion": [{"dataset": "pull", "target": "material", "image": "figs/conf.png"}],
        "notes": ["quick collection, 1 sample per class"],
    }


@pytest.fixture
def report(tmp_path):
    figs = tmp_path / "report" / "figs"
    for name, colour in [
        ("gc-knitted", "blue"),
        ("tsne-material", "green"),
        ("tsne-construction", "yellow"),
        ("conf", "white"),
    ]:
        _png(figs / f"{name}.png", colour)
    results = _results(tmp_path)
    prov = {
        "dataset_source": "/data/textiles (40 samples)",
        "seeds": [0, 1],
        "versions": {"clothlab": "0.1.0"},
        "config": {"epochs": 30},
    }
    md, html = write_textile_report(tmp_path / "report", results, prov)
    return results, prov, md, html


def test_writes_markdown_html_and_results_json(report):
    _, prov, md, html = report
    out = md.parent
    assert md.name == REPORT_FILES["md"] and html.name == REPORT_FILES["html"]
    again, prov_again = read_results(out / REPORT_FILES["json"])
    assert prov_again == prov
    assert again["gradcam"][0]["images"] == ["figs/gc-woven.png", "figs/gc-knitted.png"]
    assert again["tsne"][0]["dataset"] == "pull"  # alias normalised
    text = md.read_text()
    assert "![coloured by material](figs/tsne-material.png)" in text
    assert "/data/textiles (40 samples)" in text and '"epochs": 30' in text
    assert "quick collection" in text
    # Regenerating from the saved results gives the same page.
    write_textile_report(out, again, prov_again)
    assert md.read_text() == text


def test_html_is_self_contained(report):
    *_, html = report
    page = html.read_text()
    refs = re.findall(r"""(?:src|href)\s*=\s*["']([^"']*)""", page)
    assert len(refs) == 5  # 2 GradCAM + 2 t-SNE + 1 confusion, nothing else
    assert all(r.startswith("data:image/png;base64,") for r in refs)
    assert "<link" not in page and "url(" not in page and "<script" not in page
    woven = (html.parent / "figs" / "gc-woven.png").read_bytes()
    assert base64.b64encode(woven).decode() in page


def test_every_paper_number_and_simulated_number_is_shown(report):
    results, _, md, html = report
    for page in (md.read_text(), html.read_text()):
        for ds, rows in SVM_TABLE.items():
            for signal, cell in rows.items():
                for t in TARGETS:
                    assert f"(paper {cell.of(t):g})" in page, (ds, signal, t)
        for ds, cell in CNN_TABLE.items():
            for t in TARGETS:
                assert f"(paper {cell.of(t):g})" in page, (ds, t)
        for table in results["svm"]:
            for row in table["rows"]:
                for t in TARGETS:
                    m, s = row[t]["mean"], row[t]["std"]
                    assert f"{100 * m:.1f} ± {100 * s:.1f}" in page
        for r in results["cnn"]:
            assert f"{100 * r['mean']:.1f} ± 2.3" in page
        assert "0.91" in page and "0.58" in page  # GradCAM importance
        assert "12.2" in page or "12.3" in page  # a training time
        assert "(paper —)" in page  # D^pull has no per-signal SVM numbers in the paper


def test_reproduced_trends_are_reported_as_such(report):
    text = report[2].read_text()
    assert "Reproduced in all 9 comparisons." in text  # 6 CNN + 3 SVM datasets
    assert "NOT reproduced" not in text


def test_a_violated_trend_is_reported_as_not_reproduced(tmp_path):
    _png(tmp_path / "report" / "figs" / "gc-knitted.png", "blue")
    results = _results(tmp_path, cnn_override={("passive-twist", "material"): 0.97})
    results = {k: results[k] for k in ("svm", "cnn")}
    md, html = write_textile_report(tmp_path / "report", results, {})
    text = md.read_text()
    assert "NOT reproduced in 1 of 9 comparisons." in text  # construction-easier
    assert "NOT reproduced in 1 of 8 comparisons." in text  # pull-beats-twist
    assert (
        "CNN passive-twist: construction 88.0 % vs material 97.0 % in simulation — NOT reproduced"
        " (paper: 89.2 % vs 78.3 %)." in text
    )
    assert "CNN pull vs twist, material: passive-pull 84.6 % vs passive-twist 97.0 %" in text
    assert "NOT reproduced" in html.read_text()
    assert "not recorded" in text  # empty provenance


def _broken(tmp_path):
    results = _results(tmp_path)
    return {k: results[k] for k in ("svm", "cnn")}


def test_a_missing_key_raises_a_clear_error(tmp_path):
    results = _broken(tmp_path)
    del results["cnn"][3]["std"]
    with pytest.raises(ReportError, match=r"results\['cnn'\]\[3\] lacks key\(s\) 'std'"):
        write_textile_report(tmp_path / "r", results, {})
    assert not (tmp_path / "r" / REPORT_FILES["md"]).exists()
    results = _broken(tmp_path)
    del results["svm"][0]["rows"][2]["material"]["mean"]
    with pytest.raises(ReportError, match=r"rows\[2\]\.material needs keys 'mean' and 'std'"):
        validate_results(results)
    assert issubclass(ReportError, ClothlabError)


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda r: r.update(cnns=[]), "unknown results key"),
        (lambda r: r["cnn"][0].update(mean=87.5), "not an accuracy fraction"),
        (lambda r: r["cnn"][0].update(dataset="front-pull"), "unknown textile dataset"),
        (lambda r: r["cnn"][0].update(target="colour"), "target 'colour' is not one of"),
        (lambda r: r["cnn"][0].update(confusion=[[1, 2]]), "confusion matrix has shape"),
        (lambda r: r["cnn"].append(dict(r["cnn"][0])), "twice"),
        (lambda r: r["cnn"][0].update(train_seconds=-1.0), "not a time ≥ 0"),
        (lambda r: r["cnn"][0].update(per_split=0.5), "per_split must be a non-empty list"),
        (lambda r: r["svm"][0]["rows"][0]["material"].update(std=None), r"material\.std"),
        (
            lambda r: r.update(
                tsne=[{"dataset": "pull", "colour_by": "material", "image": "nope.png"}]
            ),
            "image 'nope.png' not found",
        ),
    ],
)
def test_bad_results_are_refused(tmp_path, edit, message):
    results = _broken(tmp_path)
    edit(results)
    with pytest.raises(ReportError, match=message):
        validate_results(results, tmp_path)


def test_gradcam_tables_show_counts_and_classes_without_examples(tmp_path):
    png = _png(tmp_path / "g.png", "red")
    table = {
        "classes": ["wool", "polyester", "cotton"],
        "channels": ["active.Fx", "active.Fz"],
        "importance": [[0.25, 0.75], [None, None], [0.5, 0.125]],
        "counts": [20, 0, 40],
    }
    entry = {"dataset": "active-pull", "target": "material", "images": [str(png)], "table": table}
    md, _ = write_textile_report(tmp_path / "r", {"gradcam": [entry]}, {})
    text = md.read_text()
    assert "| class | examples | active.Fx | active.Fz |" in text
    assert "| polyester | 0 | — | — |" in text and "| cotton | 40 | 0.50 | 0.12 |" in text
    bad = {**entry, "table": {**table, "importance": [[0.1, "x"], [0, 0], [0, 0]]}}
    with pytest.raises(ReportError, match="not a number"):
        validate_results({"gradcam": [bad]})


def test_the_classifier_modules_to_dict_spellings_are_accepted(tmp_path):
    table = {
        "dataset": "active-pull",
        "unit": "fraction",
        "train_s": 3.0,
        "rows": {"Fz": {"material": {"mean": 0.5, "std": 0.1, "accuracies": [0.4, 0.6]}}},
    }
    cnn = {
        "dataset": "active-pull",
        "target": "material",
        "mean": 0.5,
        "std": 0.0,
        "accuracies": [0.5],
        "confusion": [[1, 0, 0], [0, 1, 0], [0, 0, 1]],
        "classes": ["wool", "polyester", "cotton"],
        "train_s": 2.0,
    }
    clean = validate_results({"svm": [table], "cnn": [cnn]})
    assert clean["svm"][0]["rows"] == [{"signal": "Fz", **table["rows"]["Fz"]}]
    assert clean["svm"][0]["train_seconds"] == 3.0
    assert clean["cnn"][0]["per_split"] == [0.5] and clean["cnn"][0]["train_seconds"] == 2.0
    with pytest.raises(ReportError, match="fractions"):
        validate_results({"svm": [table | {"unit": "percent"}]})
    json.dumps(clean)
