"""Paper Table 2: fitted parameters of the six marginal families.

Usage: python scripts/table2_parameters.py OUT [--runs N] [--seed S] [--workers W]
Flies (or resumes) the campaign in OUT/campaign; writes OUT/table2_parameters.{csv,md}.
"""

from paper_common import parser, write_table

if __name__ == "__main__":
    write_table(parser(__doc__.splitlines()[0]).parse_args(), "table2_parameters")
