"""Paper Table 4: goodness of fit of the marginals of alpha_max.

Usage: python scripts/table4_gof_alpha_max.py OUT [--runs N] [--seed S] [--workers W]
Flies (or resumes) the campaign in OUT/campaign; writes OUT/table4_gof_alpha_max.{csv,md}.
"""

from paper_common import parser, write_table

if __name__ == "__main__":
    write_table(parser(__doc__.splitlines()[0]).parse_args(), "table4_gof_alpha_max")
