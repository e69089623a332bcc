// What the server may use of the engine: its public headers.
#include "kerf/io/run_record.h"
#include "kerf/run/checkpoint_file.h"
#include "kerf/run/scene_run.h"
#include "kerf/spec/canonical_json.h"

int uses_the_public_face() { return sizeof(kerf::RunControl) > 0 ? 0 : 1; }
