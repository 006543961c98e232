import os

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")  # as in CI: models are ours, nothing downloads
