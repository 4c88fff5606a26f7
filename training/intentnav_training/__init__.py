"""IntentNav training package: corpus reader, candidate policy, Intent-Aligned
Objective, trainer (single process or torch.distributed) and TorchScript export
for the C++ SDK."""

CATEGORIES = [
    "chair", "table", "picture", "cabinet", "cushion", "sofa", "bed",
    "chest_of_drawers", "plant", "sink", "toilet", "stool", "towel",
    "tv_monitor", "shower", "bathtub", "counter", "fireplace",
    "gym_equipment", "seating", "clothes",
]
# The simulator's room types (sim::RoomType order), the vocabulary of a corpus
# candidate's "room" (the auxiliary room-type target, train --room-aux).
ROOM_TYPES = ["kitchen", "living_room", "bedroom", "bathroom", "dining_room",
              "office", "hallway"]
BEV_SIZE = 64
EGO_SIZE = 32
MAX_CANDIDATES = 32
CORPUS_FORMAT = "intentnav-corpus/1"
MODEL_FORMAT = "intentnav-selector/1"
