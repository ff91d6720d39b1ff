/* pd_error — the negative codes src/ functions return; main maps them to
 * exit codes (DESIGN.md): input 2, solver 3, rendering/encoding 4, output 5,
 * SIGINT/SIGTERM/SIGHUP 130. */
#ifndef PD_ERROR_H
#define PD_ERROR_H

enum pd_error {
    PD_OK              = 0,
    PD_ERR_INPUT       = -2,    // bad scenario, option, path or unwritable output
    PD_ERR_SOLVER      = -3,    // IDA failed; the partial result is kept
    PD_ERR_RENDER      = -4,    // GL, Cairo, PNG or encoder failure
    PD_ERR_NOMEM       = -5,
    PD_ERR_OUTPUT      = -6,    // an output could not be written after the checks passed (disk full, I/O)
    PD_ERR_INTERRUPTED = -130,  // SIGINT
};

#endif
