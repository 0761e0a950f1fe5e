"""Issue 22's acceptance on the bundled case-study-2.toml at full size (a study directory).

At least 95 % of the cells assessable; every assessable cell's verdict MPM at most
MAX_PEAK_RATIO x its cell's largest simulated peak; every configuration's verdict ULS
utilisation finite, or its design-period verdict value refused with the reason written
beside it. Prints the figures; exits 1 naming the first check that fails.
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import pandas as pd

from moorfat.extremes.verdict import MAX_PEAK_RATIO


def main(directory: str) -> int:
    d = Path(directory)
    ext = pd.read_csv(d / "extremes.csv")
    conf = pd.read_csv(d / "configurations.csv")
    ret = pd.read_csv(d / "return_tension.csv")
    meta = json.loads((d / "study.json").read_text())
    share = float(ext["assessable"].mean())
    ok = ext[ext["assessable"]]
    ratio = (ok["verdict_mpm_N"] / ok["largest_peak_N"]).max()
    period = float(meta["extremes"]["design_return_period"])
    refused = ret[(ret["method"] == "verdict_long_term") & (ret["return_period_years"] == period)
                  & ret["tension_N"].isna() & ret["not_assessable_reason"].notna()]["configuration"]
    uls = conf["verdict_uls_utilisation"]
    unexplained = conf.loc[~uls.apply(math.isfinite) & ~conf["configuration"].isin(refused), "configuration"]
    print(f"case-study-2 full: {len(ext)} cells, {share:.1%} assessable; largest verdict MPM / largest peak "
          f"{ratio:.2f} (at most {MAX_PEAK_RATIO:g}); verdict ULS finite for {int(uls.apply(math.isfinite).sum())} of "
          f"{len(conf)} configurations ({len(refused)} refused with their reason), {uls.min():.2f}-{uls.max():.2f}; "
          f"{meta['wall_seconds']:.0f} s")
    if share < 0.95:
        print(f"FAIL: {share:.1%} of the cells assessable (at least 95 %)")
        return 1
    if not ratio <= MAX_PEAK_RATIO:
        print(f"FAIL: a verdict MPM is {ratio:.2f} x its cell's largest simulated peak")
        return 1
    if len(unexplained):
        print(f"FAIL: configurations {list(unexplained)} have no finite verdict ULS and no reason")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
