import numpy as np
import pytest

from clothlab.analysis.tsne import (
    TsneEmbedding,
    max_perplexity,
    plot_tsne,
    standardise_flat,
    thesis_label,
    tsne_embedding,
    tsne_for_dataset,
)
from clothlab.errors import ConfigError, UnknownNameError
from clothlab.textile.datasets import build_dataset
from clothlab.textile.traces import SampleTraces

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
CLASSES = {
    "polyester-woven": ("polyester", "woven"),
    "wool-knitted": ("wool", "knitted"),
    "cotton-woven": ("cotton", "woven"),
    "cotton-knitted": ("cotton", "knitted"),
}


def _dataset(reps: int = 10, per_class: int = 2, length: int = 30, spread: float = 0.3, seed=0):
    """Four textile classes, each a random template (scale 1) plus noise of ``spread``."""
    rng = np.random.default_rng(seed)
    samples = []
    for name, (material, construction) in CLASSES.items():
        template = rng.normal(size=(1, 2, length, 6))
        for i in range(per_class):
            noise = spread * rng.normal(size=(reps, 2, length, 6))
            pull = (template + noise).astype(np.float32)
            samples.append(
                SampleTraces(f"{name}-{i:02d}", name, material, construction, pull, -pull)
            )
    return build_dataset(samples, "active-pull", n=None)


@pytest.fixture(scope="module")
def ds():
    return _dataset()


@pytest.fixture(scope="module")
def embedding(ds):
    return tsne_embedding(ds, seed=3, perplexity=15.0, threads=1)


def _nn_agreement(coords: np.ndarray, labels: np.ndarray) -> float:
    d = np.linalg.norm(coords[:, None] - coords[None], axis=-1)
    np.fill_diagonal(d, np.inf)
    return float(np.mean(labels[d.argmin(axis=1)] == labels))


def test_embedding_is_deterministic_for_a_seed(ds, embedding):
    again = tsne_embedding(ds, seed=3, perplexity=15.0, threads=1)
    np.testing.assert_array_equal(again.coords, embedding.coords)
    assert embedding.coords.shape == (len(ds), 2)
    assert (embedding.perplexity, embedding.seed, embedding.note) == (15.0, 3, "")
    assert max_perplexity(80) == pytest.approx(79 / 3) and max_perplexity(80) > 15.0


def test_separated_clusters_stay_separated(ds, embedding):
    assert len(ds) == 80
    classes = np.unique(ds.textile_classes, return_inverse=True)[1]
    assert _nn_agreement(embedding.coords, classes) >= 0.95
    assert _nn_agreement(embedding.coords, ds.y_construction) >= 0.95
    # The noise-only control: labels carry no structure, agreement near chance.
    shuffled = np.random.default_rng(0).permutation(classes)
    assert _nn_agreement(embedding.coords, shuffled) < 0.6


def test_standardisation_is_per_channel_over_rows_and_time(ds):
    X = np.array(ds.X)
    X[..., 2] *= 1000.0  # a channel in other units must not dominate
    X[..., 5] = 7.0  # a constant channel becomes zeros, not NaN
    Z = standardise_flat(X).reshape(X.shape)
    np.testing.assert_allclose(Z[..., :5].mean(axis=(0, 1)), 0.0, atol=1e-9)
    np.testing.assert_allclose(Z[..., :5].std(axis=(0, 1)), 1.0, atol=1e-9)
    np.testing.assert_allclose(
        Z[..., 2], standardise_flat(ds.X).reshape(X.shape)[..., 2], atol=1e-5
    )
    assert np.all(Z[..., 5] == 0.0)
    with pytest.raises(ConfigError, match=r"\(N, T, C\)"):
        standardise_flat(X[0])


def test_small_datasets_clip_the_perplexity_with_a_note():
    small = _dataset(reps=3, per_class=1).subset(np.arange(6))  # 6 rows
    emb = tsne_embedding(small, perplexity=30.0, max_iter=250, threads=1)
    assert emb.perplexity == pytest.approx(5 / 3)
    assert emb.requested_perplexity == 30.0
    assert "too large for 6 rows" in emb.note
    assert np.isfinite(emb.coords).all()
    with pytest.raises(ConfigError, match="at least 4 rows"):
        tsne_embedding(small.subset([0, 1, 2]))
    with pytest.raises(ConfigError, match="positive"):
        tsne_embedding(small, perplexity=0.0)


def test_tsne_for_dataset_writes_both_colourings_and_coordinates(tmp_path, ds, embedding):
    paths = tsne_for_dataset(ds, tmp_path / "tsne", seed=3, perplexity=15.0, threads=1)
    assert set(paths) == {"construction", "material", "coords"}
    for key in ("construction", "material"):
        data = paths[key].read_bytes()
        assert data.startswith(PNG_SIGNATURE) and len(data) > 5000
        assert paths[key].name == f"tsne-active-pull-{key}.png"
    with np.load(paths["coords"]) as z:
        np.testing.assert_array_equal(z["coords"], embedding.coords)
        np.testing.assert_array_equal(z["sample_ids"], ds.sample_ids)
        np.testing.assert_array_equal(z["y_material"], ds.y_material)
        assert str(z["dataset"]) == "active-pull" and int(z["seed"]) == 3
    assert not list((tmp_path / "tsne").glob(".*.tmp"))


def test_plot_refuses_bad_input(tmp_path, ds, embedding):
    with pytest.raises(UnknownNameError, match="construction, material"):
        plot_tsne(embedding, ds, tmp_path / "x.png", colour_by="colour")
    with pytest.raises(ConfigError, match=r"needs \(80, 2\)"):
        plot_tsne(embedding.coords[:10], ds, tmp_path / "x.png")
    assert isinstance(embedding, TsneEmbedding)
    out = plot_tsne(np.asarray(embedding.coords), ds, tmp_path / "raw.png", colour_by="material")
    assert out.read_bytes().startswith(PNG_SIGNATURE)


def test_thesis_labels_are_mathtext():
    assert thesis_label("active-pull") == r"$D_{\mathrm{active}}^{\mathrm{pull}}$"
    assert thesis_label("D^twist") == r"$D^{\mathrm{twist}}$"
