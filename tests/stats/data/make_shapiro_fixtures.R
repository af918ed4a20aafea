#!/usr/bin/env Rscript
# Generates the R reference fixtures of tests/stats/*_test.cc. Run from anywhere:
#   Rscript tests/stats/data/make_shapiro_fixtures.R [OUTPUT_DIR]
# (default OUTPUT_DIR: the folder of this script). R is NOT a project dependency: it is only
# needed to regenerate these files (Debian: apt-get install r-base-core r-cran-nortest).
#
# Files written (all values printed with 17 significant digits unless noted):
#  shapiro_samples.txt   one sample per line, comma-separated, in generation order; line k
#                        (1-based) is sample k. Values are rounded to 8 significant digits
#                        (measured-data-like, with ties) and R computes its results on the
#                        values read back from this text, so both sides see the same numbers.
#  shapiro_r_results.csv sample,n,distribution,seed,W,p_value    (R's shapiro.test)
#                        plus sf_W,sf_p_value (nortest::sf.test, NA when n < 5)
#  royston/case_NN.csv   numeric CSV with a quoted header ("x1","x2",...), one case each
#  royston_r_results.csv case,variant,n,p,tests,W,e,H,p_value: Royston's H test as in R's
#                        MVN >= 6 (transcribed below, with its small-n branch fixed as in
#                        shared/reference/statistics.md); tests and W are ';'-joined lists.
suppressPackageStartupMessages(library(nortest))

args <- commandArgs(trailingOnly = TRUE)
out_dir <- if (length(args) >= 1) args[1] else {
  file_arg <- grep("^--file=", commandArgs(FALSE), value = TRUE)
  dirname(normalizePath(sub("^--file=", "", file_arg)))
}
dir.create(file.path(out_dir, "royston"), showWarnings = FALSE, recursive = TRUE)
fmt17 <- function(v) sprintf("%.17g", v)

# ---- Shapiro-Wilk battery -------------------------------------------------------------
generators <- list(
  normal      = function(n) rnorm(n, mean = 3, sd = 2),
  uniform     = function(n) runif(n),
  exponential = function(n) rexp(n),
  lognormal   = function(n) rlnorm(n),
  student_t3  = function(n) rt(n, df = 3),
  cauchy      = function(n) rcauchy(n),
  chisq1      = function(n) rchisq(n, df = 1),
  beta_half   = function(n) rbeta(n, 0.5, 0.5),
  bimodal     = function(n) c(rnorm(n %/% 2, -3), rnorm(n - n %/% 2, 3)),
  poisson3    = function(n) rpois(n, 3),               # many ties
  rounded_normal = function(n) round(rnorm(n), 1),     # ties
  gamma2      = function(n) rgamma(n, shape = 2),
  exp_cubed   = function(n) rexp(n)^3,                 # very non-normal
  large_offset = function(n) 100 + rnorm(n, sd = 0.01)  # small range, large mean
)
gen_names <- names(generators)

sizes <- c(3:100, seq(110, 500, by = 10), seq(550, 1500, by = 50),
           c(1750, 2000, 2500, 3000, 3500, 4000, 4500, 5000))
plan <- data.frame(n = sizes, distribution = gen_names[(seq_along(sizes) - 1) %% length(gen_names) + 1])
# Every distribution at the boundary sizes of the algorithm (3, 4, 5, 6, 11, 12) and at 5000.
for (n in c(3, 4, 5, 6, 11, 12, 5000)) {
  for (d in gen_names) plan <- rbind(plan, data.frame(n = n, distribution = d))
}

sample_lines <- character(nrow(plan))
results <- data.frame()
for (k in seq_len(nrow(plan))) {
  n <- plan$n[k]
  d <- plan$distribution[k]
  seed <- 20240000 + k
  repeat {
    set.seed(seed)
    x <- generators[[d]](n)
    line <- paste(sprintf("%.8g", x), collapse = ",")
    x <- as.numeric(strsplit(line, ",", fixed = TRUE)[[1]])   # the values the test reads
    if (max(x) > min(x)) break
    seed <- seed + 100000                                     # constant sample: redraw
    stopifnot(seed < 21000000)
  }
  sample_lines[k] <- line
  sw <- shapiro.test(x)
  sf_w <- NA; sf_p <- NA
  if (n >= 5) { sf <- sf.test(x); sf_w <- unname(sf$statistic); sf_p <- sf$p.value }
  results <- rbind(results, data.frame(sample = k, n = n, distribution = d, seed = seed,
    W = fmt17(unname(sw$statistic)), p_value = fmt17(sw$p.value),
    sf_W = ifelse(is.na(sf_w), "NA", fmt17(sf_w)), sf_p_value = ifelse(is.na(sf_p), "NA", fmt17(sf_p))))
}
writeLines(sample_lines, file.path(out_dir, "shapiro_samples.txt"))
write.csv(results, file.path(out_dir, "shapiro_r_results.csv"), row.names = FALSE, quote = FALSE)

# ---- Royston's H test (R's MVN >= 6 recipe) -------------------------------------------
pearson_kurtosis <- function(x) { d <- x - mean(x); length(x) * sum(d^4) / sum(d^2)^2 }
sf_w <- function(x) cor(sort(x), qnorm(ppoints(length(x), a = 3/8)))^2
royston <- function(data, variant) {
  n <- nrow(data); p <- ncol(data)
  stopifnot(n >= 4, n <= 2000, p >= 2)
  tests <- character(p); w <- numeric(p); z <- numeric(p)
  for (j in 1:p) {
    x <- data[, j]
    if (variant == "mvn" && pearson_kurtosis(x) > 3) { tests[j] <- "SF"; w[j] <- sf_w(x) }
    else { tests[j] <- "SW"; w[j] <- unname(shapiro.test(x)$statistic) }
    if (n <= 11) {
      g <- -2.273 + 0.459 * n
      m <- 0.5440 - 0.39978 * n + 0.025054 * n^2 - 0.0006714 * n^3
      s <- exp(1.3822 - 0.77857 * n + 0.062767 * n^2 - 0.0020322 * n^3)
      z[j] <- (-log(g - log(1 - w[j])) - m) / s
    } else {
      u <- log(n)
      m <- -1.5861 - 0.31082 * u - 0.083751 * u^2 + 0.0038915 * u^3
      s <- exp(-0.4803 - 0.082676 * u + 0.0030302 * u^2)
      z[j] <- (log(1 - w[j]) - m) / s
    }
  }
  nu <- 0.21364 + 0.015124 * log(n)^2 - 0.0018034 * log(n)^3
  C <- cor(data)
  NC <- C^5 * (1 - 0.715 * (1 - C)^0.715 / nu)
  c_bar <- (sum(NC) - p) / (p^2 - p)
  e <- p / (1 + (p - 1) * c_bar)
  R <- qnorm(pnorm(-z) / 2)^2
  H <- e * sum(R) / p
  list(tests = tests, w = w, e = e, H = H, p_value = pchisq(H, e, lower.tail = FALSE))
}

cases <- list(
  list(n = 4,    p = 2, gen = function(n) rnorm(n)),
  list(n = 5,    p = 2, gen = function(n) rt(n, 2)),
  list(n = 6,    p = 2, gen = function(n) rexp(n)),
  list(n = 7,    p = 3, gen = function(n) rnorm(n)),
  list(n = 8,    p = 2, gen = function(n) rlnorm(n)),
  list(n = 9,    p = 2, gen = function(n) rcauchy(n)),
  list(n = 10,   p = 2, gen = function(n) runif(n)),
  list(n = 11,   p = 3, gen = function(n) rt(n, 3)),
  list(n = 12,   p = 2, gen = function(n) rnorm(n)),
  list(n = 13,   p = 2, gen = function(n) rt(n, 2)),
  list(n = 20,   p = 3, gen = function(n) rexp(n)),
  list(n = 30,   p = 2, gen = function(n) rnorm(n)),
  list(n = 30,   p = 2, gen = function(n) rt(n, 3)),
  list(n = 50,   p = 4, gen = function(n) rlnorm(n, sdlog = 0.3)),
  list(n = 100,  p = 2, gen = function(n) rcauchy(n)),
  list(n = 200,  p = 3, gen = function(n) rnorm(n)),
  list(n = 500,  p = 2, gen = function(n) rt(n, 5)),
  list(n = 1000, p = 2, gen = function(n) rnorm(n)),
  list(n = 2000, p = 2, gen = function(n) rt(n, 4)),
  list(n = 2000, p = 3, gen = function(n) rgamma(n, 3))
)
royston_rows <- data.frame()
for (k in seq_along(cases)) {
  cs <- cases[[k]]
  set.seed(777 + k)
  data <- sapply(1:cs$p, function(j) cs$gen(cs$n))
  # Correlate the columns a little (mixing), so that e differs from p.
  mix <- diag(cs$p); mix[upper.tri(mix)] <- 0.4
  data <- data %*% mix
  text <- apply(data, 1, function(r) paste(sprintf("%.10g", r), collapse = ","))
  file <- sprintf("case_%02d.csv", k)
  header <- paste(sprintf("\"x%d\"", 1:cs$p), collapse = ",")
  writeLines(c(header, text), file.path(out_dir, "royston", file))
  data <- as.matrix(read.csv(file.path(out_dir, "royston", file)))   # what the test reads
  for (variant in c("mvn", "sw-only")) {
    r <- royston(data, variant)
    royston_rows <- rbind(royston_rows, data.frame(case = file, variant = variant,
      n = cs$n, p = cs$p, tests = paste(r$tests, collapse = ";"),
      W = paste(fmt17(r$w), collapse = ";"), e = fmt17(r$e), H = fmt17(r$H),
      p_value = fmt17(r$p_value)))
  }
}
write.csv(royston_rows, file.path(out_dir, "royston_r_results.csv"), row.names = FALSE, quote = FALSE)

# Self-check: the recipe reproduces shared/reference/statistics.md (iris setosa, 4 columns)
# when the shared folder sits beside the project (skipped otherwise).
iris_file <- file.path(out_dir, "..", "..", "..", "..", "shared", "reference", "data",
                       "royston_iris_setosa_4.csv")
if (file.exists(iris_file)) {
  r <- royston(as.matrix(read.csv(iris_file)), "mvn")
  stopifnot(abs(r$H / 31.51802735 - 1) < 1e-9, abs(r$p_value / 2.187653333e-06 - 1) < 1e-9)
  r <- royston(as.matrix(read.csv(iris_file)), "sw-only")
  stopifnot(abs(r$H / 29.07982166 - 1) < 1e-9, abs(r$p_value / 6.884683499e-06 - 1) < 1e-9)
  cat("self-check against statistics.md: ok\n")
}
cat("samples:", nrow(plan), " total values:", sum(plan$n), "\n")
