# Yade side of the peers benchmark (README.md), run by run.py:
#   yade -n -x -j THREADS yade_peers.py SNIPPET STEPS
# SNIPPET is the .py of `dem export --format yade` (box, law, dt, skin, load_spheres,
# add_walls); run from its directory. Prints "key value" lines as dem_peers does.
import math
import sys
import time

snippet, steps = sys.argv[1], int(sys.argv[2])
exec(open(snippet).read())

sphere_material = O.materials.append(FrictMat(
    young=2.0 * kn_per_diameter, poisson=stiffness_ratio,
    frictionAngle=math.atan(friction), density=density, label='spheres'))
wall_material = O.materials.append(FrictMat(
    young=2.0 * kn_per_diameter, poisson=stiffness_ratio,
    frictionAngle=math.atan(wall_friction), density=density, label='walls'))
spheres = load_spheres(sphere_material)
walls = add_walls(wall_material)
for w in walls:
    O.bodies[w].state.blockedDOFs = 'xyzXYZ'
sphere_ids = set(spheres)

collider = InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()],
                                 verletDist=0.5 * verlet_skin)
O.engines = [
    ForceResetter(),
    collider,
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()],
                    [Ip2_FrictMat_FrictMat_FrictPhys()],
                    [Law2_ScGeom_FrictPhys_CundallStrack()]),
    NewtonIntegrator(damping=0.05, gravity=(0, 0, 0)),
]
O.dt = time_step
volume = 1.0
for a in range(3):
    volume *= box_hi[a] - box_lo[a]


def summary():
    """Sphere-sphere contacts and their Love-Weber pressure (Pa, compression positive)."""
    contacts, virial = 0, 0.0
    for i in O.interactions:
        if not i.isReal or i.id1 not in sphere_ids or i.id2 not in sphere_ids:
            continue
        if i.geom.penetrationDepth <= 0:
            continue
        contacts += 1
        f = i.phys.normalForce + i.phys.shearForce  # on id2
        branch = O.bodies[i.id2].state.pos - O.bodies[i.id1].state.pos
        virial += f.dot(branch)
    return contacts, virial / (3.0 * volume)


# The first step makes the interactions (Yade keeps no contact state in the text file): it is
# not timed, as LAMMPS's set-up is not.
O.run(1, True)
c0, p0 = summary()
x0 = {i: O.bodies[i].state.pos for i in spheres}
runs0 = collider.numAction
t0 = time.time()
O.run(steps, True)
seconds = time.time() - t0
c1, p1 = summary()
moved = max((O.bodies[i].state.pos - x0[i]).norm() for i in spheres)
n = len(spheres)
print('engine yade')
print('threads %d' % O.numThreads)
print('spheres %d' % n)
print('steps %d' % steps)
print('seconds %.6f' % seconds)
print('mps %.4f' % (n * steps / seconds / 1e6))
print('contacts_start %d\npressure_start %.6g' % (c0, p0))
print('contacts_end %d\npressure_end %.6g' % (c1, p1))
print('rebuilds %d' % (collider.numAction - runs0))
print('max_displacement %.4g' % moved)
