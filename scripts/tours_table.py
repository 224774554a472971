"""Per-law figures of a tours campaign (docs/campaigns.md, "Tours"): tours reached, per-leg E_rel.

Usage: ``python scripts/tours_table.py [DIR]`` (default ``outputs/campaign/campaign-tours``), after
``bauv campaign missions/campaign-tours.yaml``. Per value of the first axis: tours reached, legs
flown, the per-leg E_rel p10 and median (reached legs), the legs with R_D > 2 I_D (a long turn
or a loop), the turn-limited efficiency median and p10, the go-arounds (R_D > 2 TL, the
campaign's ``go_arounds``), and the simulated time.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq


def main(folder: Path) -> None:
    document = json.loads((folder / "campaign.json").read_text())
    rows = pq.read_table(folder / "campaign.parquet").to_pydict()
    axis = next(path for path in document["axes"] if path != "tour")
    values = [json.loads(v) if isinstance(v, str) and v.startswith('"') else v for v in rows[axis]]
    print(
        f"| {axis} | tours reached | legs reached | E_rel p10 % | E_rel median % | R_D > 2 I_D "
        "| TL eff. median % | TL eff. p10 % | R_D > 2 TL | sim s |"
    )
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    for value in dict.fromkeys(values):
        runs = [i for i, v in enumerate(values) if v == value]
        legs = [
            (real, ideal, eff, limited)
            for i in runs
            for real, ideal, eff, limited in zip(
                rows["leg_real_distance"][i],
                rows["leg_ideal_distance"][i],
                rows["leg_efficiency"][i],
                rows["leg_turn_limited_efficiency"][i] or [None] * len(rows["leg_efficiency"][i]),
                strict=True,
            )
            if eff is not None
        ]
        efficiency = np.array([leg[2] for leg in legs])
        limited = np.array([leg[3] for leg in legs if leg[3] is not None])
        loops = sum(real > 2.0 * ideal for real, ideal, _, _ in legs)
        around = sum(rows["go_arounds"][i] or 0 for i in runs)
        reached = sum(bool(rows["reached"][i]) for i in runs)
        sim = sum(rows["sim_time"][i] or 0.0 for i in runs)
        planned = sum(rows["legs_total"][i] for i in runs)
        tl = f"{np.median(limited):.1f} | {np.percentile(limited, 10):.1f}" if len(limited) else "– | –"
        print(
            f"| {value} | {reached} of {len(runs)} | {len(legs)} of {planned} | "
            f"{np.percentile(efficiency, 10):.1f} | {np.median(efficiency):.1f} | {loops} | {tl} | "
            f"{around} | {sim:.0f} |"
        )
    speed = document.get("throughput", {})
    print(
        f"\n{document['counts']}; flown in {speed.get('wall_time', float('nan')):.1f} s "
        f"on {speed.get('workers')} workers"
    )


if __name__ == "__main__":
    main(Path(sys.argv[1]) if len(sys.argv) > 1 else Path("outputs/campaign/campaign-tours"))
