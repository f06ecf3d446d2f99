"""Sweep the ball's speed and plot what the net does: its deepest deflection, the springs it
loses, the outcome. Plots with matplotlib when it is installed, else prints the table only.

    python examples/sweep.py [--out sweep.png]
"""

import argparse

import deforma

SPEEDS = [100, 200, 300, 400, 500, 600, 800, 1000]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="sweep.png", help="the plot's PNG file")
    ap.add_argument("--layout", default="structural", help="net.layout")
    args = ap.parse_args()

    rows = []
    for v in SPEEDS:
        scene = deforma.Scene("goal", set={"net.layout": args.layout, "ball.velocity": [0, 0, -v]})
        s = deforma.Simulation(scene).run()
        rows.append((v, s["net"]["max_deflection"], s["net"]["broken"], s["ball"]["outcome"]))

    print(f"{'speed':>6} {'max deflection':>15} {'broken':>7}  outcome")
    for v, d, b, o in rows:
        print(f"{v:>6} {d:>15.1f} {b:>7}  {o}")

    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("(matplotlib is not installed: no plot; pip install matplotlib)")
        return
    fig, ax = plt.subplots(figsize=(6, 3.5))
    speeds = [r[0] for r in rows]
    ax.plot(speeds, [r[1] for r in rows], "o-", label="max deflection")
    ax.set_xlabel("ball speed (units/s)")
    ax.set_ylabel("max deflection (units)")
    ax2 = ax.twinx()
    ax2.bar(speeds, [r[2] for r in rows], width=40, alpha=0.3, color="C3", label="springs broken")
    ax2.set_ylabel("springs broken")
    ax.set_zorder(ax2.get_zorder() + 1)  # the line over the bars
    ax.patch.set_visible(False)
    for v, d, _, o in rows:
        ax.annotate(o.replace("_", " "), (v, d), fontsize=7, rotation=30)
    ax.set_title(f"goal net ({args.layout}) against ball speed")
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
