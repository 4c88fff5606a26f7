"""IntentNav training package: corpus reader, candidate policy, Intent-Aligned
Objective, trainer (single process or torch.distributed) and TorchScript export
for the C++ SDK."""

CATEGORIES = [
    "chair", "table", "picture", "cabinet", "cushion", "sofa", "bed",
    "chest_of_drawers", "plant", "sink", "toilet", "stool", "towel",
    "tv_monitor", "shower", "bathtub", "counter", "fireplace",
    "gym_equipment", "seating", "clothes",
]
BEV_SIZE = 64
EGO_SIZE = 32
MAX_CANDIDATES = 32
CORPUS_FORMAT = "intentnav-corpus/1"
MODEL_FORMAT = "intentnav-selector/1"
