"""Pair style pendular in Debian's python3-lammps: the library's C entry point registers the style
in an instance opened from Python, and two touching spheres get their bridge.
usage: python3 python_register_test.py LIBPENDULAR_LAMMPS TABLE.h5"""
import ctypes
import sys

from lammps import lammps

lib = ctypes.CDLL(sys.argv[1])
table = sys.argv[2]
lmp = lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
lib.pendular_lammps_register_handle(lmp.lmp)  # the lammps_open handle (a c_void_p)
lmp.commands_string(f"""
units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -0.004 0.006 -0.004 0.004 -0.004 0.004
create_box 1 box
create_atoms 1 single 0 0 0
create_atoms 1 single 0.002199 0 0
set atom 1 diameter 2e-3 density 2500
set atom 2 diameter 2.4e-3 density 2500
pair_style pendular {table} theta 10 suction 1e4 surface_tension 0.073 kn_per_diameter 1e7 stiffness_ratio 0.5 friction 0.5
pair_coeff * *
compute p all pair pendular
thermo_style custom step c_p[13] c_p[15]
run 1
variable bridges equal c_p[13]
variable created equal c_p[15]
""")
bridges = lmp.extract_variable("bridges")
created = lmp.extract_variable("created")
print(f"bridges {bridges}, created {created}")
lmp.close()
if bridges != 1.0 or created != 1.0:
    sys.exit("FAIL: expected one bridge formed at contact")
