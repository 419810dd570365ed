"""The paper campaign's report (scripts/paper_report.py): its runs read from a campaign's output or
its committed data, the paper's published numbers, and the README's tables, figures and written
findings. The figures are drawn without a display: the Agg backend is chosen here, before any
module of the package imports pyplot.
"""
import matplotlib

matplotlib.use("Agg")
