# yade_fcc_cohesive.py: the 4163-sphere fcc cohesive block of case A in YADE, for the
# side-by-side timing of yade_side_by_side.sh (run as: yade -n -x -j2 yade_fcc_cohesive.py STEPS).
# Same geometry (fcc sites with even index sum on a 15 x 15 x 37 grid, spacing r0 sqrt(2)),
# radius, density giving m0 = 1.12 kg, dt = 1e-4 s, no numerical damping, cohesive bonds
# between touching neighbours; YADE's stock cohesive-frictional model (its own constitutive
# law, not Matsuda-Iwase's: this compares cost per interaction and step, not physics).
import math, sys, time
from yade import utils
from yade.wrapper import *

steps = int(sys.argv[1]) if len(sys.argv) > 1 else 2000
r0, m0, dt = 0.05, 1.12, 1e-4
rho = m0 / (4.0 / 3.0 * math.pi * r0 ** 3)
nx, ny, nz = 15, 15, 37
h = r0 * math.sqrt(2.0)
O.materials.append(CohFrictMat(young=1e6 / (2 * r0), poisson=1.0, density=rho, frictionAngle=math.atan(0.6),
                               normalCohesion=1e7, shearCohesion=1e7, momentRotationLaw=True, label='rock'))
for k in range(nz):
    for j in range(ny):
        for i in range(nx):
            if (i + j + k) % 2 == 0:
                O.bodies.append(utils.sphere((i * h, j * h, k * h), r0, material='rock'))
O.engines = [
    ForceResetter(),
    InsertionSortCollider([Bo1_Sphere_Aabb(aabbEnlargeFactor=1.1)]),
    InteractionLoop([Ig2_Sphere_Sphere_ScGeom6D(interactionDetectionFactor=1.1)],
                    [Ip2_CohFrictMat_CohFrictMat_CohFrictPhys(setCohesionNow=True, setCohesionOnNewContacts=False)],
                    [Law2_ScGeom6D_CohFrictPhys_CohesionMoment()]),
    NewtonIntegrator(damping=0.0),
]
O.dt = dt
O.step()  # creates the cohesive interactions
nint = len([i for i in O.interactions if i.isReal])
O.run(50, True)  # warm-up
t0 = time.time()
O.run(steps, True)
wall = time.time() - t0
print("YADE bodies %d interactions %d steps %d wall_s %.4f us_per_step %.3f ns_per_interaction_step %.2f"
      % (len(O.bodies), nint, steps, wall, 1e6 * wall / steps, 1e9 * wall / steps / max(nint, 1)))
