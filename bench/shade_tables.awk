# Tables for bench/run.sh's shading section: reads results_shade.raw lines
# ("tag=ROW:MODE+THREADS mode=cold|warm key=value ..."), keeps per (tag,
# mode) the record of the fastest process, prints markdown.
{
    delete f
    for (i = 1; i <= NF; i++) { split($i, kv, "="); f[kv[1]] = kv[2] }
    # keep, per (tag, mode), the whole record of the fastest process
    key = f["tag"] SUBSEP f["mode"]
    tot = (f["mode"] == "warm") ? f["min_total_ms"] + 0 : f["first_total_ms"] + 0
    if (!(key in best) || tot < best[key]) {
        best[key] = tot
        for (k in f) v[key, k] = f[k]
    }
    split(f["tag"], tp, ":")
    if (!(tp[1] in seen)) { seen[tp[1]] = 1; order[++nrows] = tp[1] }
}
function g(row, what, mode, k) { return v[row ":" what, mode, k] + 0 }
function div(a, b) { return b > 0 ? a / b : 0 }
function t(row, what, mode) { return g(row, what, mode, mode == "cold" ? "first_total_ms" : "min_total_ms") }
function table(mode, title,   r, row, b1, s1, a1, b2, s2, a2) {
    printf "\n#### %s\n\n", title
    printf "| input, L = 3 | base 1 thread | shade 1 thread | **shade/base** | shade, n_S everywhere | **n_S everywhere/base** | base 2 threads | shade 2 threads | **shade/base (2 threads)** | n_S everywhere, 2 threads | base speed-up | **shade speed-up** | n_S everywhere speed-up |\n"
    printf "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    for (r = 1; r <= nrows; r++) {
        row = order[r]
        b1 = t(row, "base1", mode); s1 = t(row, "shade1", mode); b2 = t(row, "base2", mode); s2 = t(row, "shade2", mode)
        a1 = t(row, "shade-all1", mode); a2 = t(row, "shade-all2", mode)
        if (b1 == 0) continue  # not measured in this mode
        printf "| %s | %.1f | %.1f | **%.2f** | %.1f | **%.2f** | %.1f | %.1f | **%.2f** | %.1f | %.2f | **%.2f** | %.2f |\n", row, b1, s1,
            div(s1, b1), a1, div(a1, b1), b2, s2, div(s2, b2), a2, div(b1, b2), div(s1, s2), div(a1, a2)
    }
}
END {
    printf "\n### Shading pipeline: results (ms)\n"
    table("cold", "Cold: one run in a fresh process (page faults included)")
    table("warm", "Warm: minimum over repeats with freed memory kept resident")
    printf "\n#### Peak memory (cold process, MB)\n\n| input, L = 3 | base | shade | **shade/base** | shade, n_S everywhere | **n_S everywhere/base** |\n|---|---:|---:|---:|---:|---:|\n"
    for (r = 1; r <= nrows; r++) {
        row = order[r]
        pb = g(row, "base1", "cold", "peak_kb"); ps = g(row, "shade1", "cold", "peak_kb"); pa = g(row, "shade-all1", "cold", "peak_kb")
        printf "| %s | %.1f | %.1f | **%.2f** | %.1f | **%.2f** |\n", row, pb / 1024, ps / 1024, div(ps, pb), pa / 1024, div(pa, pb)
    }
    printf "\n(shading section wall time %s)\n", elapsed
}
