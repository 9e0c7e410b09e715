"""Paper Table 3: goodness of fit of the marginals of V_min.

Usage: python scripts/table3_gof_v_min.py OUT [--runs N] [--seed S] [--workers W]
Flies (or resumes) the campaign in OUT/campaign; writes OUT/table3_gof_v_min.{csv,md}.
"""

from paper_common import parser, write_table

if __name__ == "__main__":
    write_table(parser(__doc__.splitlines()[0]).parse_args(), "table3_gof_v_min")
