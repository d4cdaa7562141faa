/* fdi_runtime_example DESIGN.json LOG.csv [OUT.csv]
 *
 * Plain C99 use of the runtime's C ABI: loads a design, maps the log's columns to the design's
 * signals by name (the log of CONTRACTS.md section 4: a header "time,<signal>,...", one row per
 * sample, an empty cell or "nan" is a missing sample), runs the evaluator over every row and
 * prints the events:
 *     <time> detected
 *     <time> isolated <fault> [<fault> ...]
 *     <time> cleared
 * and a last line "samples=<n> missing=<rows with a missing value> detected=<0|1>".
 * With OUT.csv, writes per sample: time, then for each decision row its norm, value J and bit,
 * then detected and isolated. Exit status 0, or 2 on a bad design or log (message on stderr).
 */
#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fdi_runtime.h"

#define MAX_LINE 65536
#define MAX_COLS 1024

static char line[MAX_LINE];

/* Splits s at commas in place (no quoting in these logs); returns the number of fields. */
static size_t split(char* s, char** fields, size_t max) {
  size_t n = 0;
  char* p = s;
  size_t len = strlen(s);
  while (len && (s[len - 1] == '\n' || s[len - 1] == '\r')) s[--len] = '\0';
  for (;;) {
    char* comma = strchr(p, ',');
    if (n < max) fields[n] = p;
    ++n;
    if (!comma) break;
    *comma = '\0';
    p = comma + 1;
  }
  return n;
}

static char* trim(char* s) {
  char* e;
  while (isspace((unsigned char)*s)) ++s;
  e = s + strlen(s);
  while (e > s && isspace((unsigned char)e[-1])) *--e = '\0';
  return s;
}

/* 0 on success; a missing cell ("" or nan) gives NaN. */
static int parse_cell(char* cell, double* v) {
  char* end;
  cell = trim(cell);
  if (*cell == '\0' || strcmp(cell, "nan") == 0 || strcmp(cell, "NaN") == 0 || strcmp(cell, "NAN") == 0) {
    *v = NAN;
    return 0;
  }
  *v = strtod(cell, &end);
  return (*end == '\0') ? 0 : 1;
}

int main(int argc, char** argv) {
  char err[512];
  char* fields[MAX_COLS];
  size_t col_of_signal[MAX_COLS];
  size_t i, ncols, nsig, nrows, nfaults, time_col = (size_t)-1;
  fdi_design* design = NULL;
  const fdi_design_desc* desc;
  fdi_evaluator* ev = NULL;
  fdi_step_output out;
  void* mem = NULL;
  double* sample = NULL;
  FILE* log = NULL;
  FILE* csv = NULL;
  long lineno = 1, samples = 0, missing_rows = 0;
  int detected_any = 0, rc, status = 2;

  if (argc < 3 || argc > 4) {
    fprintf(stderr, "usage: %s DESIGN.json LOG.csv [OUT.csv]\n", argv[0]);
    return 2;
  }
  design = fdi_design_load(argv[1], err, sizeof err);
  if (!design) {
    fprintf(stderr, "%s\n", err);
    return 2;
  }
  desc = fdi_design_get_desc(design);
  nsig = fdi_signal_count(desc);
  nrows = fdi_row_count(desc);
  nfaults = fdi_fault_count(desc);

  log = fopen(argv[2], "r");
  if (!log) {
    fprintf(stderr, "%s: cannot open\n", argv[2]);
    goto done;
  }
  if (!fgets(line, sizeof line, log)) {
    fprintf(stderr, "%s: empty log (no header)\n", argv[2]);
    goto done;
  }
  ncols = split(line, fields, MAX_COLS);
  if (ncols > MAX_COLS || nsig > MAX_COLS) {
    fprintf(stderr, "%s: too many columns\n", argv[2]);
    goto done;
  }
  for (i = 0; i < ncols; ++i)
    if (strcmp(trim(fields[i]), "time") == 0) time_col = i;
  if (time_col == (size_t)-1) {
    fprintf(stderr, "%s: line 1: no \"time\" column\n", argv[2]);
    goto done;
  }
  for (i = 0; i < nsig; ++i) {
    size_t c;
    col_of_signal[i] = (size_t)-1;
    for (c = 0; c < ncols; ++c)
      if (strcmp(fields[c], fdi_signal_name(desc, i)) == 0) col_of_signal[i] = c;
    if (col_of_signal[i] == (size_t)-1) {
      fprintf(stderr, "%s: line 1: missing column \"%s\" that the design reads\n", argv[2], fdi_signal_name(desc, i));
      goto done;
    }
  }

  mem = malloc(fdi_workspace_size(desc));
  sample = (double*)malloc((nsig ? nsig : 1) * sizeof(double));
  rc = fdi_init(&ev, desc, mem, fdi_workspace_size(desc));
  if (rc != FDI_OK || !mem || !sample) {
    fprintf(stderr, "fdi_init failed (%d)\n", rc);
    goto done;
  }

  if (argc == 4) {
    char name[256];
    csv = fopen(argv[3], "w");
    if (!csv) {
      fprintf(stderr, "%s: cannot write\n", argv[3]);
      goto done;
    }
    fprintf(csv, "time");
    for (i = 0; i < nrows; ++i) {
      fdi_row_name(desc, i, name, sizeof name);
      fprintf(csv, ",norm_%s,J_%s,bit_%s", name, name, name);
    }
    fprintf(csv, ",detected,isolated\n");
  }

  while (fgets(line, sizeof line, log)) {
    double t, cells[MAX_COLS];
    size_t n, c;
    int any_missing = 0;
    ++lineno;
    if (line[0] == '\n' || line[0] == '\0' || (line[0] == '\r' && line[1] == '\n')) continue;
    if (!strchr(line, '\n') && !feof(log)) {
      fprintf(stderr, "%s: line %ld: longer than %d characters\n", argv[2], lineno, MAX_LINE);
      goto done;
    }
    n = split(line, fields, MAX_COLS);
    if (n != ncols) {
      fprintf(stderr, "%s: line %ld: %lu fields, the header has %lu (truncated file?)\n", argv[2], lineno,
              (unsigned long)n, (unsigned long)ncols);
      goto done;
    }
    for (c = 0; c < ncols; ++c)
      if (parse_cell(fields[c], &cells[c]) != 0) {
        fprintf(stderr, "%s: line %ld, column %lu: not a number\n", argv[2], lineno, (unsigned long)c + 1);
        goto done;
      }
    t = cells[time_col];
    if (!isfinite(t)) {
      fprintf(stderr, "%s: line %ld: missing time\n", argv[2], lineno);
      goto done;
    }
    for (i = 0; i < nsig; ++i) {
      sample[i] = cells[col_of_signal[i]];
      if (!isfinite(sample[i])) any_missing = 1;
    }
    missing_rows += any_missing;
    fdi_step(ev, t, sample, &out);
    ++samples;
    if (out.events & FDI_EVENT_DETECTED) {
      printf("%.10g detected\n", t);
      detected_any = 1;
    }
    if (out.events & FDI_EVENT_ISOLATED) {
      size_t f;
      printf("%.10g isolated", t);
      for (f = 0; f < nfaults; ++f)
        if (out.isolated_set[f]) printf(" %s", fdi_fault_name(desc, f));
      printf("\n");
    }
    if (out.events & FDI_EVENT_CLEARED) printf("%.10g cleared\n", t);
    if (csv) {
      fprintf(csv, "%.17g", t);
      for (i = 0; i < nrows; ++i) fprintf(csv, ",%.17g,%.17g,%d", out.norm[i], out.value[i], out.bit[i]);
      fprintf(csv, ",%d,%d\n", out.detected, out.isolated);
    }
  }
  printf("samples=%ld missing=%ld detected=%d\n", samples, missing_rows, detected_any);
  status = 0;
done:
  if (csv) fclose(csv);
  if (log) fclose(log);
  free(sample);
  free(mem);
  fdi_design_free(design);
  return status;
}
