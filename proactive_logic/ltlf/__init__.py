"""Linear temporal logic on finite traces (LTLf) over closed-loop traces."""
