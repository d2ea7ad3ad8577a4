"""Peer check data: capytaine's 3-D panel method on the hulls of ``tools/peer_input.py``.

Run in a separate environment (capytaine needs pandas < 3; ``make peer`` sets up ``.venv-bem``):

    .venv-bem/bin/python tools/capytaine_peer.py IN.json OUT.json

Sway and heave added mass and damping at the given frequencies, with capytaine's lid for the
irregular frequencies.  The comparison with collsim's strip theory is ``tests/test_capytaine_peer.py``.
"""
import json
import sys
import time

import capytaine as cpt
import numpy as np


def lewis_hull_mesh(h, n_theta=10):
    """Quadrilateral mesh of a hull whose stations are Lewis sections (x, a1, a3, M), closed at both ends."""
    secs = np.array(h["sections"])
    th = np.linspace(-0.5 * np.pi, 0.5 * np.pi, 2 * n_theta + 1)        # port waterline → keel → starboard
    rings = []
    for x, a1, a3, m in secs:
        y = m * ((1 + a1) * np.sin(th) - a3 * np.sin(3 * th))
        z = -m * ((1 - a1) * np.cos(th) + a3 * np.cos(3 * th))
        rings.append(np.column_stack([np.full_like(y, x), y, z]))
    dx = secs[1, 0] - secs[0, 0]
    ends = [secs[0, 0] - dx / 2, secs[-1, 0] + dx / 2]
    rings = [np.column_stack([np.full(len(th), ends[0]), rings[0][:, 1], rings[0][:, 2]])] + rings + \
            [np.column_stack([np.full(len(th), ends[1]), rings[-1][:, 1], rings[-1][:, 2]])]
    verts = np.concatenate(rings)
    k = len(th)
    faces = []
    for i in range(len(rings) - 1):
        for j in range(k - 1):
            a, b = i * k + j, i * k + j + 1
            faces.append([a, b, (i + 1) * k + j + 1, (i + 1) * k + j])
    # flat end caps (triangle fans to the ring's centre point on the waterline-keel axis)
    for i, flip in ((0, True), (len(rings) - 1, False)):
        c = len(verts)
        verts = np.vstack([verts, [rings[i][0, 0], 0.0, rings[i][:, 2].min() / 2]])
        for j in range(k - 1):
            f = [i * k + j, i * k + j + 1, c, c]
            faces.append(f if not flip else f[::-1])
    mesh = cpt.Mesh(vertices=verts, faces=np.array(faces), name="lewis_hull")
    return mesh


def solve(h):
    if h["kind"] == "box":
        mesh = cpt.mesh_parallelepiped(size=(h["length"], h["breadth"], h["draught"]),
                                       center=(0, 0, -h["draught"] / 2), resolution=tuple(h["resolution"]),
                                       missing_sides={"top"}, name="box")
    else:
        mesh = lewis_hull_mesh(h)
    lid = mesh.generate_lid(z=-0.01 * h["draught"])
    body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid, dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)))
    problems = [cpt.RadiationProblem(body=body, radiating_dof=d, omega=w, water_depth=np.inf, rho=h["rho"])
                for w in h["omega"] for d in ("Sway", "Heave")]
    ds = cpt.assemble_dataset(cpt.BEMSolver().solve_all(problems), hydrostatics=False)
    return {dof: {"A": ds["added_mass"].sel(radiating_dof=dof, influenced_dof=dof).values.tolist(),
                  "B": ds["radiation_damping"].sel(radiating_dof=dof, influenced_dof=dof).values.tolist()}
            for dof in ("Sway", "Heave")} | {"panels": int(mesh.nb_faces)}


def main(inp, out):
    t0 = time.time()
    hulls = json.load(open(inp))
    result = {"capytaine": cpt.__version__, "hulls": {name: {**h, **solve(h)} for name, h in hulls.items()}}
    result["seconds"] = time.time() - t0
    with open(out, "w") as fh:
        json.dump(result, fh, indent=1)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
