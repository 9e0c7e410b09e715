"""Paper Table 1: median, variance, skewness and kurtosis of the extremes.

Usage: python scripts/table1_describe.py OUT [--runs N] [--seed S] [--workers W]
Flies (or resumes) the campaign in OUT/campaign; writes OUT/table1_describe.{csv,md}.
"""

from paper_common import parser, write_table

if __name__ == "__main__":
    write_table(parser(__doc__.splitlines()[0]).parse_args(), "table1_describe")
