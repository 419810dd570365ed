"""The paper's campaign as this report names it and the numbers the paper publishes: the four
packings and four loading paths (R, Eq. 14), its Tables 2-4, its dry Mohr-Coulomb angles and the
strains its comparisons are read at; and the relations between a stress ratio η = q/p and
sin φ in compression and extension that convert one into the other.
"""
PACKINGS = ("dense_A", "dense_B", "loose_A", "loose_B")
RATIOS = ("R0", "R0.2", "R1", "R5")

# The paper's Tables 2-4: initial p (kPa), u_c (kPa), S_w (%), n, z_c.
PAPER_TABLES = {
    "dense_A": dict(p=11.1, n=0.375, z=6.41), "dense_A_wet": dict(p=2, uc=25, sw=7.18, n=0.380, z=6.21),
    "dense_B": dict(p=20.6, n=0.370, z=6.62), "dense_B_wet": dict(p=10, uc=125, sw=0.85, n=0.373, z=6.52),
    "loose_A": dict(p=8.1, n=0.442, z=4.96), "loose_A_wet": dict(p=2, uc=25, sw=4.17, n=0.441, z=4.84),
    "loose_B": dict(p=17.3, n=0.436, z=5.17), "loose_B_wet": dict(p=10, uc=125, sw=0.50, n=0.438, z=5.12),
    "dense_T4": dict(p=11.5, n=0.375, z=6.41),
}
PHI = {"dense": 31.0, "loose": 21.0}  # degrees, the paper's dry Mohr-Coulomb angles (c = 0)
STRAINS = (0.01, 0.02, 0.03)


# Mohr-Coulomb with c = 0: q = 6 sin φ p / (3 - sin φ) in compression, 6 sin φ p / (3 + sin φ)
# in extension, inverted for sin φ at a stress ratio η = |q|/p.
def sin_phi_compression(eta):
    return 3 * eta / (6 + eta)


def sin_phi_extension(eta):
    return 3 * eta / (6 - eta) if eta < 6 else 1.0
