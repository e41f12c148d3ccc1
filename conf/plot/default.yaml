# plot: defaults of the schema (obstacle_phase.config.Config.plot).
# Regenerate with `python -m obstacle_phase.config --write-defaults` after changing the schema;
# tests/test_config.py checks that this file and the schema agree.
# resolution of the PNG figures, dots per inch
dpi: 150
# seaborn style
style: whitegrid
# seaborn context (font sizes)
context: paper
# seaborn palette for one colour per method
palette: colorblind
# figure width, inches (heights follow each figure's layout)
width_in: 7.0
