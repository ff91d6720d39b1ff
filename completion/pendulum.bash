# bash completion for pendulum(1): subcommands, options, --set keys (asked
# from `pendulum scenario --keys`, the parser's own table) and example names.
_pendulum()
{
    local cur prev words cword
    _init_completion -n = || return

    local cmd=${words[1]}
    if ((cword == 1)); then
        COMPREPLY=($(compgen -W 'run compare sweep study plot scenario --help --version' -- "$cur"))
        return
    fi

    case $cmd in
    run)
        case $prev in
        -o | --output)
            _filedir -d
            return
            ;;
        -f | --format)
            local f=${cur##*,} head=
            [[ $cur == *,* ]] && head=${cur%,*},
            COMPREPLY=($(compgen -P "$head" -W 'png svg pdf' -- "$f"))
            compopt -o nospace
            return
            ;;
        -s | --set)
            local keys
            keys=$("${words[0]}" scenario --keys 2>/dev/null | awk '$1 !~ /</ {print $1 "="}')
            COMPREPLY=($(compgen -W "$keys" -- "$cur"))
            compopt -o nospace
            return
            ;;
        esac
        if [[ $cur == -* ]]; then
            COMPREPLY=($(compgen -W '--output --set --format --no-frames --no-video
                --no-figures --quiet --help' -- "$cur"))
            return
        fi
        _filedir ini
        ;;
    sweep)
        case $prev in
        -o | --output | --merge)
            _filedir -d
            return
            ;;
        -j | --jobs | --shard)
            return
            ;;
        -s | --set)
            local keys
            keys=$("${words[0]}" scenario --keys 2>/dev/null | awk '$1 !~ /</ {print $1 "="}')
            COMPREPLY=($(compgen -W "$keys" -- "$cur"))
            compopt -o nospace
            return
            ;;
        esac
        if [[ $cur == -* ]]; then
            COMPREPLY=($(compgen -W '--output --jobs --shard --merge --set --quiet
                --help' -- "$cur"))
            return
        fi
        _filedir ini
        ;;
    study)
        if ((cword == 2)) && [[ $cur != -* ]]; then
            COMPREPLY=($(compgen -W 'formulations tolerances all' -- "$cur"))
            return
        fi
        case $prev in
        -o | --output)
            _filedir -d
            return
            ;;
        --rtol | --repeats)
            return
            ;;
        -s | --set)
            local keys
            keys=$("${words[0]}" scenario --keys 2>/dev/null | awk '$1 !~ /</ {print $1 "="}')
            COMPREPLY=($(compgen -W "$keys" -- "$cur"))
            compopt -o nospace
            return
            ;;
        esac
        if [[ $cur == -* ]]; then
            COMPREPLY=($(compgen -W '--output --set --rtol --repeats --quiet --help' -- "$cur"))
            return
        fi
        _filedir ini
        ;;
    plot)
        case $prev in
        -o | --output)
            _filedir -d
            return
            ;;
        -l | --label)
            return
            ;;
        -f | --format)
            local f=${cur##*,} head=
            [[ $cur == *,* ]] && head=${cur%,*},
            COMPREPLY=($(compgen -P "$head" -W 'png svg pdf' -- "$f"))
            compopt -o nospace
            return
            ;;
        esac
        if [[ $cur == -* ]]; then
            COMPREPLY=($(compgen -W '--output --label --format --help' -- "$cur"))
            return
        fi
        _filedir -d
        ;;
    compare)
        case $prev in
        --tolerance | --max-pixels | --threshold | --report-frames | --dpi | --max-image-pixels | --max-video-pixels | --only | -j | --jobs)
            return
            ;;
        --format)
            COMPREPLY=($(compgen -W 'text github' -- "$cur"))
            return
            ;;
        --color-threshold | --min-ssim | --max-region)
            return
            ;;
        --color-metric)
            COMPREPLY=($(compgen -W 'oklab yiq' -- "$cur"))
            return
            ;;
        --png-trns)
            COMPREPLY=($(compgen -W 'apply matplotlib' -- "$cur"))
            return
            ;;
        --abs | --rel | --key | --factor)
            return
            ;;
        -o | --output)
            _filedir
            return
            ;;
        --report | --generate)
            _filedir -d
            return
            ;;
        --diff | --mask)
            _filedir png
            return
            ;;
        --hashes | --write-hashes)
            _filedir json
            return
            ;;
        --junit)
            _filedir xml
            return
            ;;
        --manifest)
            _filedir
            return
            ;;
        esac
        if [[ $cur == -* ]]; then
            COMPREPLY=($(compgen -W '--tolerance --max-pixels --threshold --ignore-aa --mask
                --manifest --no-manifest --strict --dpi --max-image-pixels --max-video-pixels --jobs --update --generate
                --hashes --write-hashes --diff --report --report-frames --junit --json
                --verbose --help --color-threshold --color-metric --composite --png-trns
                --min-ssim --max-region --only --format --env --abs --rel --key --interpolate
                --calibrate --factor --output --flaky' -- "$cur"))
            return
        fi
        _filedir
        ;;
    scenario)
        if [[ $cur == -* ]]; then
            COMPREPLY=($(compgen -W '--keys --list --man --help' -- "$cur"))
            return
        fi
        local names
        names=$("${words[0]}" scenario --list 2>/dev/null | awk '{print $1}')
        COMPREPLY=($(compgen -W "$names" -- "$cur"))
        ;;
    esac
} &&
    complete -F _pendulum pendulum
