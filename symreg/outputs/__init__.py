"""What symreg shows: text reports, figures, decision-diagram exports, the web viewer and the
notebook views."""
