"""Python bindings (ctypes) of libasphaltdem, a discrete-element library for asphalt mixtures.

The C headers (include/asphaltdem/*.h) are the reference; this package mirrors them:

- World (world.h): materials, balls, clumps, state by id as numpy arrays, stats, contacts;
- LinearModel, BurgersModel (contact.h), assigned with World.set_contact_model();
- Plane, Box, Cylinder, UserFixture (fixture.h), owned by their world;
- Integrator (integrator.h): run_steps(), run_until() with optional Python callbacks;
- asphaltdem.material (material.h): the macro Burger's model, when the library has it;
- Specimen (specimen.h, asphaltdem.specimen): virtual asphalt specimens, files, sections;
- Wheel, WheelTracking (wheel_tracking.h, asphaltdem.wheel_tracking): the loaded rolling
  wheel and the virtual wheel tracking test (rut depth, DS, the skeleton's micromechanics);
- Snapshot (io.h, asphaltdem.snapshot): HDF5 + XDMF snapshots that ParaView opens;
- checkpoint_write, checkpoint_restore, checkpoint_extra (io.h, asphaltdem.checkpoint): stop
  a run of a world and go on later, bit for bit.

Every failing C call raises asphaltdem.Error (a RuntimeError) with .status, .name and the
library's message. Units are SI throughout. The library is found through ASPHALTDEM_LIBRARY,
next to the package, or on the system search path (see asphaltdem._lib); a library of another
major version is refused at import.
"""

from ._lib import (EXPECTED_MAJOR, ClosedError, Error, check_major, has_material,
                   material_missing, status_name, status_str)
from ._lib import path as library_path
from ._lib import version as library_version
from ._lib import version_number as library_version_number
from .contact import BurgersModel, ContactModel, LinearModel
from .fixture import WALL_CONTACT_DTYPE, Box, Cylinder, Fixture, Plane, UserFixture
from .integrator import Integrator
from .specimen import Specimen
from .world import CONTACT_DTYPE, CONTACT_STATE_DTYPE, FIELDS, World

__version__ = library_version

from . import specimen  # noqa: F401

if has_material:
    from . import material  # noqa: F401

from . import experiment  # noqa: F401
from .experiment import (Servo, creep_test_calibrate, creep_test_elastic_run,
                         creep_test_micro_predict, creep_test_run, experiment_missing,
                         has_experiment)

__all__ = ["Box", "BurgersModel", "CONTACT_DTYPE", "CONTACT_STATE_DTYPE", "ClosedError",
           "ContactModel", "Cylinder", "EXPECTED_MAJOR", "Error", "FIELDS", "Fixture",
           "Integrator", "LinearModel", "Plane", "Specimen",
           "UserFixture", "WALL_CONTACT_DTYPE", "World",
           "check_major", "has_material", "library_path", "library_version",
           "library_version_number", "material_missing", "status_name", "status_str"]
__all__ += ["Servo", "creep_test_calibrate", "creep_test_elastic_run", "creep_test_micro_predict",
            "creep_test_run", "experiment_missing", "has_experiment"]

from . import wheel_tracking  # noqa: F401
from .wheel_tracking import Wheel, WheelTracking, has_wheel_tracking

__all__ += ["Wheel", "WheelTracking", "has_wheel_tracking", "wheel_tracking"]

from . import snapshot  # noqa: F401
from .snapshot import Snapshot, has_snapshot, read_snapshots

__all__ += ["Snapshot", "has_snapshot", "read_snapshots", "snapshot"]

from . import checkpoint  # noqa: F401
from .checkpoint import checkpoint_extra, checkpoint_restore, checkpoint_write, has_checkpoint

__all__ += ["checkpoint", "checkpoint_extra", "checkpoint_restore", "checkpoint_write",
            "has_checkpoint"]
