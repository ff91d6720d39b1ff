#include "data/fmt17.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <string.h>

typedef unsigned __int128 u128;

/* 5^p as (high, low) 64-bit halves, p = 0..55 (5^55 < 2^128). */
static const uint64_t pow5[56][2] = {
    { 0x0000000000000000u, 0x0000000000000001u },  // 5^0
    { 0x0000000000000000u, 0x0000000000000005u },  // 5^1
    { 0x0000000000000000u, 0x0000000000000019u },  // 5^2
    { 0x0000000000000000u, 0x000000000000007du },  // 5^3
    { 0x0000000000000000u, 0x0000000000000271u },  // 5^4
    { 0x0000000000000000u, 0x0000000000000c35u },  // 5^5
    { 0x0000000000000000u, 0x0000000000003d09u },  // 5^6
    { 0x0000000000000000u, 0x000000000001312du },  // 5^7
    { 0x0000000000000000u, 0x000000000005f5e1u },  // 5^8
    { 0x0000000000000000u, 0x00000000001dcd65u },  // 5^9
    { 0x0000000000000000u, 0x00000000009502f9u },  // 5^10
    { 0x0000000000000000u, 0x0000000002e90eddu },  // 5^11
    { 0x0000000000000000u, 0x000000000e8d4a51u },  // 5^12
    { 0x0000000000000000u, 0x0000000048c27395u },  // 5^13
    { 0x0000000000000000u, 0x000000016bcc41e9u },  // 5^14
    { 0x0000000000000000u, 0x000000071afd498du },  // 5^15
    { 0x0000000000000000u, 0x0000002386f26fc1u },  // 5^16
    { 0x0000000000000000u, 0x000000b1a2bc2ec5u },  // 5^17
    { 0x0000000000000000u, 0x000003782dace9d9u },  // 5^18
    { 0x0000000000000000u, 0x00001158e460913du },  // 5^19
    { 0x0000000000000000u, 0x000056bc75e2d631u },  // 5^20
    { 0x0000000000000000u, 0x0001b1ae4d6e2ef5u },  // 5^21
    { 0x0000000000000000u, 0x000878678326eac9u },  // 5^22
    { 0x0000000000000000u, 0x002a5a058fc295edu },  // 5^23
    { 0x0000000000000000u, 0x00d3c21bcecceda1u },  // 5^24
    { 0x0000000000000000u, 0x0422ca8b0a00a425u },  // 5^25
    { 0x0000000000000000u, 0x14adf4b7320334b9u },  // 5^26
    { 0x0000000000000000u, 0x6765c793fa10079du },  // 5^27
    { 0x0000000000000002u, 0x04fce5e3e2502611u },  // 5^28
    { 0x000000000000000au, 0x18f07d736b90be55u },  // 5^29
    { 0x0000000000000032u, 0x7cb2734119d3b7a9u },  // 5^30
    { 0x00000000000000fcu, 0x6f7c40458122964du },  // 5^31
    { 0x00000000000004eeu, 0x2d6d415b85acef81u },  // 5^32
    { 0x00000000000018a6u, 0xe32246c99c60ad85u },  // 5^33
    { 0x0000000000007b42u, 0x6fab61f00de36399u },  // 5^34
    { 0x000000000002684cu, 0x2e58e9b04570f1fdu },  // 5^35
    { 0x00000000000c097cu, 0xe7bc90715b34b9f1u },  // 5^36
    { 0x00000000003c2f70u, 0x86aed236c807a1b5u },  // 5^37
    { 0x00000000012ced32u, 0xa16a1b11e8262889u },  // 5^38
    { 0x0000000005e0a1fdu, 0x2712875988becaadu },  // 5^39
    { 0x000000001d6329f1u, 0xc35ca4bfabb9f561u },  // 5^40
    { 0x0000000092efd1b8u, 0xd0cf37be5aa1cae5u },  // 5^41
    { 0x00000002deaf189cu, 0x140c16b7c528f679u },  // 5^42
    { 0x0000000e596b7b0cu, 0x643c7196d9ccd05du },  // 5^43
    { 0x00000047bf19673du, 0xf52e37f2410011d1u },  // 5^44
    { 0x00000166bb7f0435u, 0xc9e717bb45005915u },  // 5^45
    { 0x00000701a97b150cu, 0xf18376a85901bd69u },  // 5^46
    { 0x000023084f676940u, 0xb7915149bd08b30du },  // 5^47
    { 0x0000af298d050e43u, 0x95d69670b12b7f41u },  // 5^48
    { 0x00036bcfc1194751u, 0xed30f03375d97c45u },  // 5^49
    { 0x00111b0ec57e6499u, 0xa1f4b1014d3f6d59u },  // 5^50
    { 0x00558749db77f700u, 0x29c77506823d22bdu },  // 5^51
    { 0x01aba4714957d300u, 0xd0e549208b31adb1u },  // 5^52
    { 0x085a36366eb71f04u, 0x147a6da2b7f86475u },  // 5^53
    { 0x29c30f1029939b14u, 0x6664242d97d9f649u },  // 5^54
    { 0xd0cf4b50cfe20765u, 0xfff4b4e3f741cf6du },  // 5^55
};

enum { P_MAX = 55 };

/* n = m * 5^p: three 64-bit limbs, least significant first. */
static void mul_pow5(uint64_t m, int p, uint64_t n[3])
{
    u128 lo = (u128)m * pow5[p][1];
    u128 hi = (u128)m * pow5[p][0] + (uint64_t)(lo >> 64);
    n[0] = (uint64_t)lo;
    n[1] = (uint64_t)hi;
    n[2] = (uint64_t)(hi >> 64);
}

/* bit b of n */
static int bit(const uint64_t n[3], int b) { return (int)((n[b / 64] >> (b % 64)) & 1); }

/* Any bit of n below b set? */
static int any_below(const uint64_t n[3], int b)
{
    for (int k = 0; k < 3; k++) {
        int lo = 64 * k;
        if (b <= lo) return 0;
        uint64_t mask = b - lo >= 64 ? ~(uint64_t)0 : (((uint64_t)1 << (b - lo)) - 1);
        if (n[k] & mask) return 1;
    }
    return 0;
}

/* floor(n / 2^r) when it fits in 64 bits (the caller knows it does); 0 < r < 192. */
static uint64_t shr(const uint64_t n[3], int r)
{
    int w = r / 64, b = r % 64;
    uint64_t lo = w < 3 ? n[w] : 0, hi = w + 1 < 3 ? n[w + 1] : 0;
    return b ? (lo >> b) | (hi << (64 - b)) : lo;
}

/* The 17-digit integer d with v = d * 10^(E-16) rounded half-even, for
 * a = m * 2^e; 0 if out of the exact range. */
static uint64_t digits17(uint64_t m, int e, int E, uint64_t* trunc)
{
    int p = 16 - E;
    if (p < 0 || p > P_MAX) return 0;
    uint64_t n[3];
    mul_pow5(m, p, n);
    int s = p + e;  // a * 10^p = n * 2^s
    if (s >= 0) {
        if (n[2] || n[1] || s >= 64 || (n[0] >> (63 - s)) > 1) return UINT64_MAX;  // >= 2^63: too big
        return *trunc = n[0] << s;
    }
    int r = -s;
    if (r >= 192) return 0;
    // The quotient must fit in 64 bits: nothing at or above bit r + 64.
    int top = r + 64;
    if (top < 192) {
        int w = top / 64, b = top % 64;
        if (n[w] >> b) return UINT64_MAX;
        for (int k = w + 1; k < 3; k++)
            if (n[k]) return UINT64_MAX;
    }
    uint64_t d = *trunc = shr(n, r);
    int half = bit(n, r - 1), rest = any_below(n, r - 1);
    if (half && (rest || (d & 1))) d++;
    return d;
}

static int fallback(double v, char* out)
{
    return snprintf(out, 32, "%.17g", v);
}

int pd_fmt17(double v, char* out)
{
    uint64_t b;
    memcpy(&b, &v, sizeof b);
    int neg = (int)(b >> 63), be = (int)((b >> 52) & 0x7ff);
    uint64_t frac = b & (((uint64_t)1 << 52) - 1);
    if (be == 0 && frac == 0) {
        if (neg) {
            memcpy(out, "-0", 3);
            return 2;
        }
        memcpy(out, "0", 2);
        return 1;
    }
    if (be == 0 || be == 0x7ff) return fallback(v, out);  // subnormal, Inf, NaN
    uint64_t m = frac | (uint64_t)1 << 52;
    int e = be - 1075;
    // floor(log10 |v|) or one less, from the binary exponent; the loop
    // below corrects it on the exact digits.
    int E = (int)floor((double)(be - 1023) * 0.30102999566398120);
    static const uint64_t lo17 = 10000000000000000u, hi17 = 100000000000000000u;
    uint64_t d = 0, t = 0;
    for (int tries = 0; tries < 4; tries++) {
        d = digits17(m, e, E, &t);
        if (d == 0) return fallback(v, out);
        // E is right when the exact value (not only its rounding) has 17 digits.
        if (d == UINT64_MAX || t >= hi17) E++;
        else if (t < lo17) E--;
        else break;
    }
    if (d < lo17 || d >= hi17) return fallback(v, out);
    char dig[17];
    for (int i = 16; i >= 0; i--) {
        dig[i] = (char)('0' + d % 10);
        d /= 10;
    }
    int nd = 17;
    while (nd > 1 && dig[nd - 1] == '0') nd--;  // %g drops trailing zeros
    char* o = out;
    if (neg) *o++ = '-';
    if (E < -4 || E >= 17) {
        *o++ = dig[0];
        if (nd > 1) {
            *o++ = '.';
            memcpy(o, dig + 1, (size_t)nd - 1);
            o += nd - 1;
        }
        *o++ = 'e';
        int x = E;
        *o++ = x < 0 ? '-' : '+';
        if (x < 0) x = -x;
        if (x >= 100) *o++ = (char)('0' + x / 100);
        *o++ = (char)('0' + x / 10 % 10);
        *o++ = (char)('0' + x % 10);
    } else if (E >= 0) {
        int ni = E + 1;  // integer digits
        memcpy(o, dig, (size_t)ni);
        o += ni;
        if (nd > ni) {
            *o++ = '.';
            memcpy(o, dig + ni, (size_t)(nd - ni));
            o += nd - ni;
        }
    } else {
        *o++ = '0';
        *o++ = '.';
        for (int z = 0; z < -E - 1; z++) *o++ = '0';
        memcpy(o, dig, (size_t)nd);
        o += nd;
    }
    *o = 0;
    return (int)(o - out);
}
