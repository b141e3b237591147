"""Which `raio render` options raio-farm passes to every tile, which it reads itself, and which
it refuses. tests/farm checks this table against `raio render --help`, so a new raio option
cannot slip through unhandled."""

# Given to every tile's raio as they are: raio validates them (in raio-farm's preflight).
# Options a raio build lacks are refused by that preflight.
PASS_VALUE = ("--width", "--height", "--spp", "--depth", "--backend", "--cpu-batch", "--device",
              "--balance", "--seed", "--intersect", "--accel", "--ambient", "--background", "--environment-rotation",
              "--environment-scale", "--exposure", "--tonemap", "--scene", "--look-at", "--fov")
PASS_FLAG = ("--validation", "--no-textures")
# Options naming a file on the client: it is shipped with the scene, and each worker's raio
# gets the path of the worker's copy.
PASS_FILE = ("--environment",)

# Read by raio-farm: --threads is per task; --aov also picks the channels stitched; --camera,
# --crop and --crop-window decide the tiles; -o, --stats and -q are the farm's own.
FARM_READ = ("--threads", "--aov", "--camera", "--crop", "--crop-window", "--output", "--stats", "--quiet")

# Meaningless for a farm, with the reason given to the user.
REFUSED = {
    "--print-graph": "not available in raio-farm (run raio render --print-graph)",
    "--crops-from-stdin": "is how raio-farm talks to its workers' raio; not an option of raio-farm",
    "--allow-external-uris": "not available in raio-farm: it ships only the files beside the scene to its workers",
    "--time-limit": "not available in raio-farm: every tile renders all its samples (lower --spp instead)",
    "--log-level": "not available in raio-farm: its workers' messages come back in their answers (-q quiets the farm)",
    "--bit-depth": "not available in raio-farm: it writes 8-bit PNG or float EXR",
    "--exr-type": "not available in raio-farm: it writes float EXR",
    "--alpha": "not available in raio-farm: its stitcher writes colour and AOV channels only",
}

# raio's AOV names. raio checks them only against an output file, and the farm's preflight
# names none (its raio renders nothing), so the farm checks them; tests/farm compares this
# list with raio's own error message.
AOVS = ("depth", "z", "normal", "albedo", "primid")

# Options of `raio render --help` that only the command-line parser itself has.
HELP_ONLY = ("--help",)


def known():
    return set(PASS_VALUE) | set(PASS_FLAG) | set(PASS_FILE) | set(FARM_READ) | set(REFUSED) | set(HELP_ONLY)
