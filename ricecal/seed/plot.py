"""A picture of one seed: side (x-z) and top (x-y) views of its spheres."""

from __future__ import annotations

from pathlib import Path

from ricecal.seed.model import SeedModel


def plot_seed(seed: SeedModel, path: Path) -> Path:
    """Write a PNG with the x-z and x-y projections; bud spheres in green."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Circle

    fig, axes = plt.subplots(2, 1, figsize=(7, 4.2), sharex=True)
    for ax, (j, label) in zip(axes, ((2, "z (thickness)"), (1, "y (width)")), strict=True):
        for c, r, bud in zip(seed.centers * 1e3, seed.radii * 1e3, seed.is_bud, strict=True):
            ax.add_patch(
                Circle(
                    (c[0], c[j]), r, facecolor="tab:green" if bud else "wheat",
                    edgecolor="k", alpha=0.6, lw=0.6,
                )
            )
        ax.set_aspect("equal")
        ax.autoscale_view()
        ax.set_ylabel(f"{label} / mm")
        ax.grid(alpha=0.3)
    axes[-1].set_xlabel("x (length) / mm")
    axes[0].set_title(f"rice bud seed {seed.state}: {seed.n_spheres} spheres "
                      f"({int(seed.is_bud.sum())} bud)")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
