"""Paper Table 5: copula parameters and goodness of fit.

Usage: python scripts/table5_copulas.py OUT [--runs N] [--seed S] [--workers W]
Flies (or resumes) the campaign in OUT/campaign; writes OUT/table5_copulas.{csv,md}.
"""

from paper_common import parser, write_table

if __name__ == "__main__":
    write_table(parser(__doc__.splitlines()[0]).parse_args(), "table5_copulas")
