# corpus/: see README.md
