# refrender/: see README.md
