"""Figures drawn from kerf's CSV reports, as PNG files (matplotlib, Agg backend)."""
