"""Textile taxonomy, material cards, pull/twist experiments and F/T datasets."""
