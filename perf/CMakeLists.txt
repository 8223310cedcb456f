# perf/: see README.md
