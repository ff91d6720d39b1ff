#!/usr/bin/env bash
. "$(dirname "$0")/../lib/test-lib.sh"
finish
