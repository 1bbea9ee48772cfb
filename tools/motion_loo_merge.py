#!/usr/bin/python3
"""Merges the folds of scripts/motion_loo.sh into one table (docs/motion.md).

Usage: tools/motion_loo_merge.py RESULTS_DIR   (writes RESULTS_DIR/loo.json and loo.md)

Per rate and test drive: IMU-only t_rel / r_rel (KITTI devkit definition) of the free INS, the
fixed-sigma NHC (sigma chosen on the fold's validation drive) and the learned measurements with
their ablations; outage-study medians (10/20/30/60 s) of the EKF, the fixed NHC and the learned
measurements; training cost.
"""
import json
import math
import statistics
import sys
from pathlib import Path

IMU_RUNS = ["imu_free", "imu_fixed_nhc", "imu_fixed_nhc_vframe", "imu_learned_chosen", "imu_learned_nhc", "imu_learned_speed",
            "imu_learned_nhc_speed", "imu_learned_nhc_speed_stops"]
STUDY_RUNS = ["study_ekf", "study_fixed_nhc", "study_fixed_nhc_vframe", "study_learned"]
# Tuned through the filter on the training drives (dkf motion tune): the fixed constraint's two
# sigmas in the vehicle frame, and the learned sigmas' calibration.
TUNED_IMU = ["imu_fixed_tuned", "imu_motion_tuned"]
TUNED_STUDY = ["study_fixed_tuned", "study_motion_tuned"]
# Then the IMU error model's factors tuned the same way, each calibration kept (`experimental.tune_mode: filter_noise`),
# and the consider update in the outage study (chosen per fold on the validation drive).
NOISE_IMU = ["imu_fixed_tuned_noise", "imu_motion_tuned_noise"]
NOISE_STUDY = ["study_fixed_tuned_noise", "study_motion_tuned_noise", "study_fixed_tuned_consider",
               "study_motion_tuned_consider"]


def load(p):
    try:
        return json.loads(Path(p).read_text())
    except (OSError, ValueError):
        return None


def fmt(x, nd=2):
    return "–" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{x:.{nd}f}"


def imu_cells(row, acc):
    """'t_rel (r_rel)' for each run named by acc's keys, in order; each finite t_rel appended to acc[run]."""
    cells = []
    for r in acc:
        t, rr = row[r]["t_rel_pct"], row[r]["r_rel_deg_per_100m"]
        cells.append(f"{fmt(t)} ({fmt(rr)})")
        if t is not None and not math.isnan(t):
            acc[r].append(t)
    return cells


def ratio(a, b):
    return a / b if a is not None and b else None


def tuned_tables(rate, rows):
    """The runs tuned through the filter against each other and against the validation-grid ones."""
    lines = [f"## {rate}: tuned through the filter on the training drives (IMU-only t_rel %, r_rel in brackets)", "",
             "| test drive | fixed NHC, vehicle frame (grid on val) | fixed, tuned [sigma lat/up m/s] | learned nhc (as trained) "
             "| learned, tuned [log scale, exponent lat; up] | tuned learned / tuned fixed | training t_rel fixed → tuned, learned → tuned | tuning s |",
             "|---|---:|---:|---:|---:|---:|---|---:|"]
    cols = {k: [] for k in ("imu_fixed_nhc_vframe", "imu_fixed_tuned", "imu_learned_nhc", "imu_motion_tuned")}
    rats = []
    for row in rows:
        cells = imu_cells(row, cols)
        tf, tl = row["tune_fixed"], row["tune_learned"]
        if tf.get("fixed_sigma_mps"):
            cells[1] += " [" + "/".join(fmt(x, 3) for x in tf["fixed_sigma_mps"]) + "]"
        if tl.get("best"):
            b = tl["best"]
            cells[3] += (f" [{fmt(b['log_scale_lat'])}, {fmt(b['exponent_lat'])}; "
                         f"{fmt(b['log_scale_up'])}, {fmt(b['exponent_up'])}]")
        q = ratio(row["imu_motion_tuned"]["t_rel_pct"], row["imu_fixed_tuned"]["t_rel_pct"])
        if q is not None:
            rats.append(q)
        train = (f"{fmt(tf.get('train_mean_t_rel_pct_start'))} → {fmt(tf.get('train_mean_t_rel_pct_best'))}, "
                 f"{fmt(tl.get('train_mean_t_rel_pct_start'))} → {fmt(tl.get('train_mean_t_rel_pct_best'))}")
        secs = (tf.get("seconds") or 0) + (tl.get("seconds") or 0)
        lines.append(f"| {row['drive']} | " + " | ".join(cells) + f" | {fmt(q)} | {train} | {fmt(secs, 0)} |")
    lines.append("| **mean** | " + " | ".join(fmt(statistics.mean(v)) if v else "–" for v in cols.values()) +
                 f" | median {fmt(statistics.median(rats)) if rats else '–'} | | |")
    lines += ["", f"## {rate}: outage study with GNSS, tuned through the filter (median horizontal error at the outage end, m)", "",
              "| test drive | fixed, tuned 10/20/30/60 s | learned, tuned | learned tuned / fixed tuned at 30 s | at 60 s | learned tuned / fixed NHC (IMU axes, grid) at 30 s | at 60 s |",
              "|---|---|---|---:|---:|---:|---:|"]
    rs = {k: [] for k in ("t30", "t60", "f30", "f60")}
    for row in rows:
        def series(r):
            return "/".join(fmt(row[r].get(L, {}).get("median")) for L in ("10", "20", "30", "60"))
        cells = []
        for base, key in (("study_fixed_tuned", "t"), ("study_fixed_nhc", "f")):
            for L in ("30", "60"):
                q = ratio(row["study_motion_tuned"].get(L, {}).get("median"), row[base].get(L, {}).get("median"))
                if q is not None:
                    rs[key + L].append(q)
                cells.append(fmt(q))
        lines.append(f"| {row['drive']} | {series('study_fixed_tuned')} | {series('study_motion_tuned')} | " +
                     " | ".join(cells) + " |")
    lines.append("| **median ratio** | | | " + " | ".join(fmt(statistics.median(v)) if v else "–" for v in rs.values()) + " |")
    lines.append("")
    return lines


def chosen_study(row, tuned):
    """The study run of a tuned variant with the consider update as the fold's validation drive chose."""
    pick = dict(c.split(":") for c in (row.get("study_consider") or "").split() if ":" in c)
    return f"study_{tuned}_consider" if pick.get(tuned) == "1" else f"study_{tuned}"


def noise_tables(rate, rows):
    """The IMU error model's factors tuned through the filter, and the consider update in the study."""
    if not any(row.get("imu_motion_tuned_noise", {}).get("t_rel_pct") is not None for row in rows):
        return []
    lines = [f"## {rate}: the IMU error model's factors tuned through the filter (IMU-only t_rel %, r_rel in brackets)", "",
             "| test drive | fixed, tuned | + noise factors | learned, tuned | + noise factors [ARW, VRW, gyro bias, acc bias] "
             "| training t_rel learned tuned → + noise | validation | tuning s |",
             "|---|---:|---:|---:|---:|---|---|---:|"]
    cols = {k: [] for k in ("imu_fixed_tuned", "imu_fixed_tuned_noise", "imu_motion_tuned", "imu_motion_tuned_noise")}
    for row in rows:
        cells = imu_cells(row, cols)
        tj = row.get("tune_motion_tuned_noise") or {}
        f = tj.get("filter_noise_factors_best") or {}
        cells[3] += " [" + ", ".join(fmt(f.get(k)) for k in ("arw", "vrw", "gyro_bias", "acc_bias")) + "]"
        lines.append(f"| {row['drive']} | " + " | ".join(cells) +
                     f" | {fmt(tj.get('train_mean_t_rel_pct_start'))} → {fmt(tj.get('train_mean_t_rel_pct_best'))}"
                     f" | {fmt(tj.get('val_mean_t_rel_pct_start'))} → {fmt(tj.get('val_mean_t_rel_pct_best'))}"
                     f" | {fmt(tj.get('seconds'), 0)} |")
    lines.append("| **mean** | " + " | ".join(fmt(statistics.mean(v)) if v else "–" for v in cols.values()) + " | | | |")
    lines += ["", f"## {rate}: outage study, tuned variants with the noise factors and with the consider update "
              "(median horizontal error at 30 / 60 s, m; ratio to the fixed NHC in the IMU axes)", "",
              "| test drive | fixed NHC (IMU axes) | learned tuned | + noise factors | consider | consider, chosen on val "
              "| fixed tuned | + noise factors | consider | consider, chosen on val |",
              "|---|---|---|---|---|---|---|---|---|---|"]
    runs = ["study_motion_tuned", "study_motion_tuned_noise", "study_motion_tuned_consider", "chosen:motion_tuned",
            "study_fixed_tuned", "study_fixed_tuned_noise", "study_fixed_tuned_consider", "chosen:fixed_tuned"]
    rats = {r: {"30": [], "60": []} for r in runs}
    for row in rows:
        base = row["study_fixed_nhc"]
        cells = ["/".join(fmt(base.get(L, {}).get("median")) for L in ("30", "60"))]
        for r in runs:
            name = chosen_study(row, r.split(":")[1]) if r.startswith("chosen:") else r
            st = row.get(name) or {}
            cells.append("/".join(fmt(st.get(L, {}).get("median")) for L in ("30", "60")))
            for L in ("30", "60"):
                q = ratio(st.get(L, {}).get("median"), base.get(L, {}).get("median"))
                if q is not None:
                    rats[r][L].append(q)
        lines.append(f"| {row['drive']} | " + " | ".join(cells) + " |")
    lines.append("| **median ratio 30 / 60 s** | | " + " | ".join(
        "/".join(fmt(statistics.median(rats[r][L])) if rats[r][L] else "–" for L in ("30", "60")) for r in runs) + " |")
    lines.append("")
    return lines


def main(out):
    out = Path(out)
    merged = {}
    for rate_dir in sorted(out.glob("*hz")):
        rate = rate_dir.name
        rows = []
        for fold in sorted(rate_dir.iterdir()):
            info = load(fold / "fold.json")
            if info is None:
                continue
            row = {"drive": fold.name, **info}
            for r in IMU_RUNS + TUNED_IMU + NOISE_IMU:
                s = load(fold / r / "summary.json")
                od = (s or {}).get("odometry") or {}
                row[r] = {"t_rel_pct": od.get("t_rel_pct"), "r_rel_deg_per_100m": od.get("r_rel_deg_per_100m"),
                          "path_m": od.get("path_length_m"),
                          "motion": (s or {}).get("motion")}
            for r in STUDY_RUNS + TUNED_STUDY + NOISE_STUDY:
                s = load(fold / r / "summary.json")
                row[r] = {str(int(x["length_s"])): {"median": x["median_horiz_end_m"], "p95": x["p95_horiz_end_m"]}
                          for x in (s or {}).get("outage_study", [])}
            tr = load(fold / "train.json") or {}
            row["train"] = {k: tr.get(k) for k in ("seconds", "best_epoch", "best_val_loss", "parameters",
                                                    "train_records", "vehicle_frame_rpy_deg")}
            for k in ("learned", "fixed"):
                tj = load(fold / f"tune_{k}.json") or {}
                row[f"tune_{k}"] = {x: tj.get(x) for x in ("best", "evaluations", "seconds", "fixed_sigma_mps",
                                                          "train_mean_t_rel_pct_start", "train_mean_t_rel_pct_best",
                                                          "val_mean_t_rel_pct_start", "val_mean_t_rel_pct_best")}
            for k in ("motion_tuned_noise", "fixed_tuned_noise"):
                tj = load(fold / f"tune_{k}.json") or {}
                row[f"tune_{k}"] = {x: tj.get(x) for x in ("filter_noise_factors_best", "evaluations", "seconds",
                                                          "train_mean_t_rel_pct_start", "train_mean_t_rel_pct_best",
                                                          "val_mean_t_rel_pct_start", "val_mean_t_rel_pct_best")}
            rows.append(row)
        merged[rate] = rows
    sweep = load(out / "sweep.json")
    (out / "loo.json").write_text(json.dumps({"folds": merged, "sweep": sweep}, indent=2) + "\n")

    lines = ["# Leave-one-drive-out: learned motion measurements against the fixed NHC", ""]
    for rate, rows in merged.items():
        lines += [f"## {rate}: IMU-only dead reckoning, t_rel % (r_rel deg/100 m)", "",
                  "| test drive | path m | free INS | fixed NHC [sigma] | fixed NHC, vehicle frame [sigma] | learned, chosen on val [use] | learned nhc | learned speed | nhc+speed | nhc+speed+stops | training s |",
                  "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
        means = {r: [] for r in IMU_RUNS}
        for row in rows:
            cells = imu_cells(row, means)
            cells[1] = f"{cells[1]} [{row['nhc_sigma_mps']}]"
            cells[2] = f"{cells[2]} [{row.get('nhc_vframe_sigma_mps')}]"
            cells[3] = f"{cells[3]} [{row.get('learned_use')} x{row.get('speed_sigma_scale')}]"
            lines.append(f"| {row['drive']} | {fmt(row['imu_fixed_nhc']['path_m'], 0)} | " + " | ".join(cells) +
                         f" | {fmt(row['train']['seconds'], 1)} |")
        lines.append("| **mean** | | " + " | ".join(fmt(statistics.mean(v)) if v else "–" for v in means.values()) + " | |")
        lines += ["", f"## {rate}: outage study with GNSS, median horizontal error at the outage end, m", "",
                  "| test drive | EKF 10/20/30/60 s | fixed NHC | fixed NHC, vehicle frame | learned | learned / fixed at 30 s | at 60 s | learned / fixed (vehicle frame) at 30 s | at 60 s |",
                  "|---|---|---|---|---|---:|---:|---:|---:|"]
        ratios = {"30": [], "60": []}
        ratios_v = {"30": [], "60": []}
        for row in rows:
            def series(r):
                return "/".join(fmt(row[r].get(L, {}).get("median")) for L in ("10", "20", "30", "60"))
            rat = []
            for L in ("30", "60"):
                a = row["study_learned"].get(L, {}).get("median")
                b = row["study_fixed_nhc"].get(L, {}).get("median")
                q = a / b if a is not None and b else None
                if q is not None:
                    ratios[L].append(q)
                rat.append(fmt(q))
            for L in ("30", "60"):
                a = row["study_learned"].get(L, {}).get("median")
                b = row.get("study_fixed_nhc_vframe", {}).get(L, {}).get("median")
                q = a / b if a is not None and b else None
                if q is not None:
                    ratios_v[L].append(q)
                rat.append(fmt(q))
            lines.append(f"| {row['drive']} | {series('study_ekf')} | {series('study_fixed_nhc')} | "
                         f"{series('study_fixed_nhc_vframe')} | {series('study_learned')} | " + " | ".join(rat) + " |")
        lines.append("| **median ratio** | | | | | " + " | ".join(
            fmt(statistics.median(r[L])) if r[L] else "–" for r in (ratios, ratios_v) for L in ("30", "60")) + " |")
        lines.append("")
        lines += tuned_tables(rate, rows)
        lines += noise_tables(rate, rows)
    if sweep:
        lines.append(f"Sweep wall time {sweep.get('wall_s')} s with {sweep.get('jobs')} parallel jobs.")
    (out / "loo.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])
