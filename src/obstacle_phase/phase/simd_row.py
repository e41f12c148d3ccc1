"""The lane-parallel DTW kernel's loops as explicit LLVM vector code (:func:`_make_simd_rows`).

:func:`obstacle_phase.phase.dtw.banded_open_end_simd` runs up to ``LANES`` DTW passes at once; its buffers hold
the lane index innermost (``[row parity][column][lane]``), so that one cell of every lane is one vector. numba
leaves LLVM's SLP vectoriser off and fully unrolls a constant 4-iteration lane loop before the loop vectoriser
sees it (checked in the optimised assembly: scalar ``vminsd``), so the pass's rows are written here as
``@intrinsic`` functions that emit ``<W x double>`` / ``<W x i64>`` operations directly (W = 4 or LANES).

Every operation is the one numba emits for the one-lane kernel's Python, lane by lane: ``max(a, b)`` is
``select(b > a, b, a)`` and ``min(a, b)`` ``select(b < a, b, a)`` (numba's ``do_minmax``), ``abs`` is
``llvm.fabs``, comparisons are ordered, no fast-math flags (so no FMA contraction): each lane's results are
bit for bit those of :func:`obstacle_phase.phase.dtw.banded_open_end_lanes` for that lane alone.
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

#: lanes of the buffers (the lane stride); a pass of at most 4 lanes runs 256-bit vectors (AVX2), one of more 8
#: (512-bit with AVX-512; LLVM splits them on a machine without it)
LANES = 8
#: rows of the per-lane state array ``lanep`` (LANES columns each): the band of the row about to be computed
#: (first and last column, as floats; +inf / -inf once the lane is off), the band's slope and half width, the
#: row minimum, and in row LP_UNION the previous row's union [lo, hi]
LP_LO, LP_HI, LP_SLOPE, LP_H, LP_ROWMIN, LP_UNION = 0, 1, 2, 3, 4, 5
#: ... and the lanes' transforms f = s_y (RS' - t_y) (:func:`simd_fill_segments`)
LP_SY, LP_TY = 6, 7
#: rows of ``lanep``
LP_ROWS = 8
#: the buffers' columns beyond RS': index 0 is column -1 (a sentinel) and three spare columns follow the last one,
#: so that the sentinels after the previous row's union (columns up to its last + 3) are written unconditionally
COL_PAD = 4


def _vec(builder, ptr, idx, vty):
    return builder.bitcast(builder.gep(ptr, [idx]), vty.as_pointer())


def _make_simd_rows(width):
    """The intrinsic below for vectors of ``width`` lanes (the buffers' lane stride stays LANES)."""

    @intrinsic
    def simd_rows(typingctx, cs, rows, plen, seg, lanep, l1, m_cols, shift, wp, sq, bounded, denom, abandon_at):
        """Every row of :func:`obstacle_phase.phase.dtw.banded_open_end_simd` in one loop of vector code (what
        :func:`simd_row` does for one row, the rows' loop included, so that the lanes' bands and the previous
        row's union stay in registers from row to row). Returns 0, or 1 when the pass has no match (every lane
        off, or, with ``bounded``, the row minimum over the lanes divided by ``denom`` at or above ``abandon_at``:
        the one-lane kernel's abandon bound). The last row's bands are left in ``lanep[LP_LO], lanep[LP_HI]``."""
        for a in (cs, rows, plen, seg, lanep):
            if not isinstance(a, types.Array) or a.layout != "C":
                raise TypeError("simd_rows: C-contiguous arrays expected")
        sig = types.int64(cs, rows, plen, seg, lanep, l1, m_cols, shift, wp, sq, bounded, denom, abandon_at)

        def codegen(context, builder, signature, args):
            ats = signature.args
            i64 = ir.IntType(64)
            dbl = ir.DoubleType()
            vd = ir.VectorType(dbl, width)
            vi = ir.VectorType(i64, width)
            vb = ir.VectorType(ir.IntType(1), width)
            cs_a = context.make_array(ats[0])(context, builder, args[0])
            cs_p = cs_a.data
            nr_i = builder.extract_value(cs_a.shape, 0)
            rows_p, plen_p, seg_p, lp_p = (context.make_array(ats[k])(context, builder, args[k]).data
                                           for k in range(1, 5))
            l1_i, m_i = (context.cast(builder, args[k], ats[k], types.int64) for k in (5, 6))
            shift_f, wp_f = (context.cast(builder, args[k], ats[k], types.float64) for k in (7, 8))
            sq_b, bnd_b = (context.cast(builder, args[k], ats[k], types.boolean) for k in (9, 10))
            denom_f, abandon_f = (context.cast(builder, args[k], ats[k], types.float64) for k in (11, 12))

            def ci(x):
                return ir.Constant(i64, x)

            def splat(x, vty):
                v = ir.Constant(vty, ir.Undefined)
                for q in range(width):
                    v = builder.insert_element(v, x, ci(q))
                return v

            def const(x, vty, ety):
                return ir.Constant(vty, [ir.Constant(ety, x)] * width)

            def smin(a, b):
                return builder.select(builder.fcmp_ordered("<", b, a), b, a)

            def smax(a, b):
                return builder.select(builder.fcmp_ordered(">", b, a), b, a)

            vmax, vmin = smax, smin  # numba's max / min, lane by lane

            def imax(a, b):
                return builder.select(builder.icmp_signed(">", b, a), b, a)

            def lane_row(k):
                return _vec(builder, lp_p, ci(k * LANES), vd)

            def hreduce(v, f):
                acc = builder.extract_element(v, ci(0))
                for q in range(1, width):
                    acc = f(acc, builder.extract_element(v, ci(q)))
                return acc

            def vfunc(name):
                return cgutils.get_or_insert_function(builder.module, ir.FunctionType(vd, [vd]),
                                                      f"llvm.{name}.v{width}f64")

            fabs, floor, ceil = vfunc("fabs"), vfunc("floor"), vfunc("ceil")
            step = ci(LANES)
            inf = float("inf")
            zero_d, one_d, half_d, inf_d = (const(x, vd, dbl) for x in (0.0, 1.0, 0.5, inf))
            ninf_d = const(-inf, vd, dbl)
            zero_i, one_i = const(0, vi, i64), const(1, vi, i64)
            buf_cols = builder.extract_value(context.make_array(ats[1])(context, builder, args[1]).shape, 1)
            stride = builder.mul(buf_cols, step)  # one row parity, flat
            slope = builder.load(lane_row(LP_SLOPE), align=8)
            h = builder.load(lane_row(LP_H), align=8)
            lo0 = builder.load(lane_row(LP_LO), align=8)
            hi0 = builder.load(lane_row(LP_HI), align=8)
            shift_s, wp_s = splat(shift_f, vd), splat(wp_f, vd)
            sq_s = splat(sq_b, vb)
            l1_s = splat(builder.sitofp(l1_i, dbl), vd)
            top = splat(builder.sitofp(builder.sub(m_i, ci(1)), dbl), vd)
            status = cgutils.alloca_once_value(builder, ci(0))

            def centre_of(row):  # band_centre: float(i) in the extension, l1 + (i - l1) slope after it
                ext = splat(builder.sitofp(row, dbl), vd)
                line = builder.fadd(l1_s, builder.fmul(splat(builder.sitofp(builder.sub(row, l1_i), dbl), vd), slope))
                return builder.select(splat(builder.icmp_signed("<", row, l1_i), vb), ext, line)

            entry = builder.block
            row_head = builder.append_basic_block("rows.head")
            row_body = builder.append_basic_block("rows.body")
            row_live = builder.append_basic_block("rows.live")
            no_match = builder.append_basic_block("rows.nomatch")
            finish = builder.append_basic_block("rows.finish")
            exit_ = builder.append_basic_block("rows.exit")
            builder.branch(row_head)

            builder.position_at_end(row_head)
            i_i = builder.phi(i64)
            lo_in = builder.phi(vd)
            hi_in = builder.phi(vd)
            plo = builder.phi(i64)
            phi = builder.phi(i64)
            i_i.add_incoming(ci(0), entry)
            lo_in.add_incoming(lo0, entry)
            hi_in.add_incoming(hi0, entry)
            plo.add_incoming(ci(0), entry)  # the union of the row before row 0: empty
            phi.add_incoming(ci(-1), entry)
            builder.cbranch(builder.icmp_signed("<", i_i, nr_i), row_body, finish)

            builder.position_at_end(row_body)
            # a lane whose band is empty is off from here on (its one-lane pass returns NO_MATCH there)
            off = builder.fcmp_ordered(">", lo_in, hi_in)
            lo = builder.select(off, inf_d, lo_in)
            hi = builder.select(off, ninf_d, hi_in)
            lo_u = hreduce(lo, smin)
            hi_u = hreduce(hi, smax)
            builder.cbranch(builder.fcmp_ordered("<=", lo_u, hi_u), row_live, no_match)

            builder.position_at_end(row_live)
            LO = builder.fptosi(lo_u, i64)
            HI = builder.fptosi(hi_u, i64)
            p_i = builder.and_(i_i, ci(1))
            base_p = builder.mul(p_i, stride)
            base_r = builder.mul(builder.sub(ci(1), p_i), stride)
            centre = centre_of(i_i)
            lo_f = builder.fadd(lo, shift_s)
            hi_f = builder.fadd(hi, shift_s)

            def sentinel(col):  # column col (index col + 1) of the previous row
                o = builder.add(base_r, builder.mul(builder.add(col, ci(1)), step))
                builder.store(inf_d, _vec(builder, rows_p, o, vd), align=8)
                builder.store(zero_i, _vec(builder, plen_p, o, vi), align=8)

            # the previous row's cells this row reads outside its union [plo, phi] (LO - 1 .. HI): +inf. Branch-free
            # for the usual case: column plo - 1 always (read when LO = plo) and phi + 1 .. phi + 3 (the buffers'
            # COL_PAD spare columns hold them at the end); stores beyond HI are harmless (every row sets what it
            # reads outside the previous union); a loop for the rest, empty unless the bands jump by more than
            # three columns per row
            sentinel(builder.sub(plo, ci(1)))
            for d in (1, 2, 3):
                sentinel(builder.add(phi, ci(d)))
            first = imax(builder.add(phi, ci(4)), LO)
            with cgutils.for_range_slice(builder, first, builder.add(HI, ci(1)), ci(1), inc=True) as (col, _):
                sentinel(col)

            o0 = builder.mul(builder.add(LO, ci(1)), step)
            cur0 = builder.add(base_p, o0)
            prev0 = builder.add(base_r, o0)
            shi0 = builder.add(stride, o0)
            n_cells = builder.add(builder.sub(HI, LO), ci(1))
            xi_s = splat(builder.load(builder.gep(cs_p, [i_i])), vd)
            dprev = builder.sub(prev0, step)
            diag0 = builder.load(_vec(builder, rows_p, dprev, vd), align=8)
            diag_len0 = builder.load(_vec(builder, plen_p, dprev, vi), align=8)
            # row 0: D[0, j] = c(0, j) + D[0, j - 1], D[0, -1] = 0 (the general step with +inf above gives it)
            left0 = builder.select(builder.icmp_signed("==", i_i, ci(0)), zero_d, inf_d)
            jf0 = splat(builder.fadd(lo_u, shift_f), vd)

            pre = builder.block
            head = builder.append_basic_block("cells.head")
            body = builder.append_basic_block("cells.body")
            done = builder.append_basic_block("cells.done")
            builder.branch(head)
            builder.position_at_end(head)
            k = builder.phi(i64)
            jf = builder.phi(vd)
            left = builder.phi(vd)
            left_len = builder.phi(vi)
            diag = builder.phi(vd)
            diag_len = builder.phi(vi)
            rmin = builder.phi(vd)
            k.add_incoming(ci(0), pre)
            jf.add_incoming(jf0, pre)
            left.add_incoming(left0, pre)
            left_len.add_incoming(zero_i, pre)
            diag.add_incoming(diag0, pre)
            diag_len.add_incoming(diag_len0, pre)
            rmin.add_incoming(inf_d, pre)
            builder.cbranch(builder.icmp_signed("<", k, n_cells), body, done)

            builder.position_at_end(body)
            off_k = builder.mul(k, step)
            lo_j = builder.load(_vec(builder, seg_p, builder.add(o0, off_k), vd), align=8)
            hi_j = builder.load(_vec(builder, seg_p, builder.add(shi0, off_k), vd), align=8)
            # dtw._local_cost: max(max(lo_j - xi, xi - hi_j), 0.0), squared when sq, plus the soft band's penalty
            c = vmax(vmax(builder.fsub(lo_j, xi_s), builder.fsub(xi_s, hi_j)), zero_d)
            c = builder.fmul(c, builder.select(sq_s, c, one_d))
            dist = builder.fsub(builder.call(fabs, [builder.fsub(jf, centre)]), half_d)
            c = builder.fadd(c, builder.fmul(wp_s, vmax(dist, zero_d)))
            # outside the lane's own band: its sentinel (+inf, path length 0); the local cost is set to +inf there,
            # off the serial chain (+inf + min(t, left) is +inf: the predecessors are >= 0 or +inf)
            inb = builder.and_(builder.fcmp_ordered(">=", jf, lo_f), builder.fcmp_ordered("<=", jf, hi_f))
            c = builder.select(inb, c, inf_d)
            # dtw._cell_step: up and diagonal combined first, the plain recursion's ties
            cur_o = builder.add(cur0, off_k)
            prev_o = builder.add(prev0, off_k)
            up = builder.load(_vec(builder, rows_p, prev_o, vd), align=8)
            up_len = builder.load(_vec(builder, plen_p, prev_o, vi), align=8)
            dle = builder.fcmp_ordered("<=", diag, up)
            t = builder.select(dle, diag, up)
            t_len = builder.select(dle, diag_len, up_len)
            take = builder.select(dle, builder.fcmp_ordered("<=", t, left), builder.fcmp_ordered("<", t, left))
            d_new = builder.fadd(c, vmin(t, left))
            len_new = builder.select(inb, builder.add(builder.select(take, t_len, left_len), one_i), zero_i)
            builder.store(d_new, _vec(builder, rows_p, cur_o, vd), align=8)
            builder.store(len_new, _vec(builder, plen_p, cur_o, vi), align=8)
            rmin_new = vmin(rmin, d_new)
            body_end = builder.block
            k.add_incoming(builder.add(k, ci(1)), body_end)
            jf.add_incoming(builder.fadd(jf, one_d), body_end)
            left.add_incoming(d_new, body_end)
            left_len.add_incoming(len_new, body_end)
            diag.add_incoming(up, body_end)
            diag_len.add_incoming(up_len, body_end)
            rmin.add_incoming(rmin_new, body_end)
            builder.branch(head)

            builder.position_at_end(done)
            # the abandon bound: no lane's normalised cost can fall below abandon_at any more
            row_min = hreduce(rmin, smin)
            cut = builder.and_(bnd_b, builder.fcmp_ordered(">=", builder.fdiv(row_min, denom_f), abandon_f))
            nxt = builder.add(i_i, ci(1))
            # band_next for every lane (kept as it is after the last row): the centre of row i + 1, never left of
            # this row's lo
            nc = centre_of(nxt)
            nlo = vmax(vmax(builder.call(floor, [builder.fsub(nc, h)]), zero_d), lo)
            nhi = vmin(builder.call(ceil, [builder.fadd(nc, h)]), top)
            more = splat(builder.icmp_signed("<", nxt, nr_i), vb)
            lo_next = builder.select(more, nlo, lo)
            hi_next = builder.select(more, nhi, hi)
            done_end = builder.block
            i_i.add_incoming(nxt, done_end)
            lo_in.add_incoming(lo_next, done_end)
            hi_in.add_incoming(hi_next, done_end)
            plo.add_incoming(LO, done_end)
            phi.add_incoming(HI, done_end)
            builder.cbranch(cut, no_match, row_head)

            builder.position_at_end(no_match)
            builder.store(ci(1), status)
            builder.branch(exit_)

            builder.position_at_end(finish)
            builder.store(lo_in, lane_row(LP_LO), align=8)
            builder.store(hi_in, lane_row(LP_HI), align=8)
            builder.branch(exit_)

            builder.position_at_end(exit_)
            return builder.load(status)

        return sig, codegen

    return simd_rows


def _make_simd_fill_segments(width):
    """The intrinsic below for vectors of ``width`` lanes (the buffers' lane stride stays LANES)."""

    @intrinsic
    def simd_fill_segments(typingctx, rs, lanep, seg, j_max, segment):
        """:func:`obstacle_phase.phase.dtw.fill_segments` for every lane at once: ``seg[0, j + 1, q], seg[1, j + 1, q]
        = min, max(f_j, f_j+1)`` (``f_j`` alone at the last column; both ``f_j`` when not ``segment``) for
        ``j = 0 .. j_max``, ``f = lanep[LP_SY, q] (rs - lanep[LP_TY, q])``, the same operations lane by lane."""
        for a in (rs, lanep, seg):
            if not isinstance(a, types.Array) or a.layout != "C":
                raise TypeError("simd_fill_segments: C-contiguous arrays expected")
        sig = types.void(rs, lanep, seg, j_max, segment)

        def codegen(context, builder, signature, args):
            ats = signature.args
            i64 = ir.IntType(64)
            dbl = ir.DoubleType()
            vd = ir.VectorType(dbl, width)
            rs_a = context.make_array(ats[0])(context, builder, args[0])
            rs_p = rs_a.data
            m_i = builder.extract_value(rs_a.shape, 0)
            lp_p = context.make_array(ats[1])(context, builder, args[1]).data
            seg_p = context.make_array(ats[2])(context, builder, args[2]).data
            jmax_i = context.cast(builder, args[3], ats[3], types.int64)
            seg_b = context.cast(builder, args[4], ats[4], types.boolean)

            def ci(x):
                return ir.Constant(i64, x)

            def splat(x):
                v = ir.Constant(vd, ir.Undefined)
                for q in range(width):
                    v = builder.insert_element(v, x, ci(q))
                return v

            sy = builder.load(_vec(builder, lp_p, ci(LP_SY * LANES), vd), align=8)
            ty = builder.load(_vec(builder, lp_p, ci(LP_TY * LANES), vd), align=8)
            buf_cols = builder.extract_value(context.make_array(ats[2])(context, builder, args[2]).shape, 1)
            stride = builder.mul(buf_cols, ci(LANES))  # seg[1] starts one parity later

            def f_at(j):
                return builder.fmul(sy, builder.fsub(splat(builder.load(builder.gep(rs_p, [j]))), ty))

            with cgutils.for_range_slice(builder, ci(0), builder.add(jmax_i, ci(1)), ci(1), inc=True) as (j, _):
                fa = f_at(j)
                nxt = builder.add(j, ci(1))
                has_next = builder.icmp_signed("<", nxt, m_i)
                # rs[j + 1] read only when it exists (a select would still load past the end)
                fb_p = cgutils.alloca_once_value(builder, fa)
                with builder.if_then(has_next):
                    builder.store(f_at(nxt), fb_p)
                fb = builder.load(fb_p)
                lo = builder.select(builder.fcmp_ordered("<", fb, fa), fb, fa)  # numba's min(fa, fb)
                hi = builder.select(builder.fcmp_ordered(">", fb, fa), fb, fa)  # numba's max(fa, fb)
                lo = builder.select(seg_b, lo, fa)
                hi = builder.select(seg_b, hi, fa)
                o = builder.mul(nxt, ci(LANES))  # column j at index j + 1
                builder.store(lo, _vec(builder, seg_p, o, vd), align=8)
                builder.store(hi, _vec(builder, seg_p, builder.add(stride, o), vd), align=8)
            return context.get_dummy_value()

        return sig, codegen

    return simd_fill_segments


#: the intrinsics for 4 lanes (256-bit vectors) and for every lane (LANES, 512-bit with AVX-512): a pass of at
#: most four lanes runs the narrow ones (a 512-bit vector costs about 1.3 of a 256-bit one here)
simd_rows4, simd_rows8 = _make_simd_rows(4), _make_simd_rows(LANES)
simd_fill_segments4, simd_fill_segments8 = _make_simd_fill_segments(4), _make_simd_fill_segments(LANES)
