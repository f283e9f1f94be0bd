"""Files and results on top of evolution: run and genome files and their checks, CSV
export, the measures of a genome (analysis) and the paper's claims judged on them."""
