"""Mass properties (core/config/mass.py): the three forms and their errors.

References: the inertia of point masses about their common CG (parallel-axis theorem worked
by hand) and of a homogeneous box, m (b^2 + c^2) / 12.
"""

import numpy as np
import pytest
from pydantic import ValidationError

from vortexhub.core.config.mass import MassProperties, inertia_tensor


def test_direct_tensor_is_kept():
    J = [[0.2, 0.0, -0.01], [0.0, 0.3, 0.0], [-0.01, 0.0, 0.45]]
    m = MassProperties(mass=2.5, cg_B=(0.1, 0, 0), inertia_B=J)
    np.testing.assert_array_equal(m.tensor(), J)
    np.testing.assert_array_equal(m.cg(), [0.1, 0, 0])


def test_principal_and_products_follow_the_etkin_convention():
    m = MassProperties(mass=1.0, principal=(1.0, 2.0, 2.5), products=(0.1, 0.2, 0.3))
    np.testing.assert_array_equal(m.tensor(), [[1.0, -0.1, -0.2], [-0.1, 2.0, -0.3],
                                               [-0.2, -0.3, 2.5]])
    assert m.cg_B == (0.0, 0.0, 0.0)
    np.testing.assert_array_equal(inertia_tensor((1, 2, 2.5)), np.diag([1.0, 2.0, 2.5]))


def test_two_point_masses_about_their_cg():
    # 1 kg at (1, 0, 0) and 1 kg at (-1, 0, 0.5): CG at (0, 0, 0.25)
    m = MassProperties(components=[
        {"type": "point", "mass": 1.0, "position_B": (1.0, 0.0, 0.0)},
        {"type": "point", "mass": 1.0, "position_B": (-1.0, 0.0, 0.5)},
    ])
    assert m.mass == 2.0
    np.testing.assert_allclose(m.cg(), [0.0, 0.0, 0.25])
    # relative positions (1, 0, -0.25) and (-1, 0, 0.25): Ixx = 2 * 0.0625, Iyy = 2 * 1.0625,
    # Izz = 2 * 1, Ixz = sum x z m = 2 * (-0.25) -> J_xz = +0.5
    np.testing.assert_allclose(m.tensor(), [[0.125, 0, 0.5], [0, 2.125, 0], [0.5, 0, 2.0]])


def test_box_and_point_with_own_inertia():
    m = MassProperties(components=[
        {"type": "box", "mass": 12.0, "center_B": (0.0, 0.0, 0.0), "size": (1.0, 2.0, 3.0)},
        {"type": "point", "mass": 1.0, "position_B": (0.0, 0.0, 0.0),
         "inertia_B": [[0.1, 0, 0], [0, 0.2, 0], [0, 0, 0.3]]},
    ])
    np.testing.assert_allclose(np.diag(m.tensor()), [13.0 + 0.1, 10.0 + 0.2, 5.0 + 0.3])


@pytest.mark.parametrize("data, message", [
    ({"mass": 1.0}, "give the inertia"),
    ({"principal": (1, 1, 1)}, "'mass' \\[kg\\] is required"),
    ({"mass": 1.0, "principal": (1, 1, 1), "inertia_B": np.eye(3).tolist()},
     "either 'inertia_B' or 'principal'"),
    ({"mass": 1.0, "principal": (1, 1, 3)}, "triangle inequality"),
    ({"mass": 1.0, "inertia_B": [[1, 0.1, 0], [0, 1, 0], [0, 0, 1]]}, "symmetric"),
    ({"mass": 1.0, "principal": (1, 1, 1), "products": (2, 0, 0)}, "positive definite"),
    ({"mass": 1.0, "components": [{"type": "point", "mass": 1, "position_B": (0, 0, 0)}]},
     "either 'components' or mass"),
    ({"components": []}, "'components' is empty"),
    ({"mass": -1.0, "principal": (1, 1, 1)}, "greater than 0"),
    ({"mass": 1.0, "principal": (1, 1, 1), "ixx": 1}, "Extra inputs"),
])
def test_bad_mass_blocks_are_refused(data, message):
    with pytest.raises(ValidationError, match=message):
        MassProperties.model_validate(data)
