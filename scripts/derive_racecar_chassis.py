#!/usr/bin/env python3
"""Prints the figures src/envs/models/racecar_navigation.xml takes from Safety-Gymnasium's racecar:
its chassis as the physics sees it, without the chassis mesh file.

The chassis is the racecar's only mesh that the physics uses. MuJoCo collides a mesh through its
convex hull, and its body's mass properties come from the mesh's volume (density 5). So the hull's
vertices (in the compiled mesh's frame, as MuJoCo stores them: float32) and the body's compiled
mass, centre of mass and principal inertia are all the model needs; the other meshes are drawing
only (contype 0, density 0, on bodies with their own inertial). Run with the test command's
environment (Safety-Gymnasium 1.0.0, MuJoCo 2.3.3):

    build/pyenv/bin/python scripts/derive_racecar_chassis.py
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(__file__), "..", "tests", "python"))
import conftest  # noqa: F401,E402  (Safety-Gymnasium 1.0.0 on Python 3.11)


def main():
    import safety_gymnasium

    env = safety_gymnasium.make("SafetyRacecarGoal0-v0")
    env.reset(seed=0)
    model = env.unwrapped.task.model
    mesh = model.mesh("chassis_differential").id
    graph, at = model.mesh_graph, model.mesh_graphadr[mesh]
    hull = graph[at + 2 + graph[at]: at + 2 + 2 * graph[at]]  # the hull's vertices, by mesh index
    first = model.mesh_vertadr[mesh]
    vertices = model.mesh_vert[first + hull]
    body = model.body("car_body").id
    geom = [g for g in range(model.ngeom) if model.geom_bodyid[g] == body and model.geom_contype[g]][0]
    g17 = lambda values: " ".join(f"{v:.17g}" for v in values)  # noqa: E731
    print(f"hull: {len(hull)} of {model.mesh_vertnum[mesh]} vertices")
    print('vertex="' + "  ".join(" ".join(f"{float(c):.9g}" for c in v) for v in vertices) + '"')
    print(f'geom pos="{g17(model.geom_pos[geom])}" quat="{g17(model.geom_quat[geom])}"')
    print(f'inertial pos="{g17(model.body_ipos[body])}" quat="{g17(model.body_iquat[body])}" '
          f'mass="{model.body_mass[body]:.17g}" diaginertia="{g17(model.body_inertia[body])}"')


if __name__ == "__main__":
    main()
