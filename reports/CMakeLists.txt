# reports/: see README.md
