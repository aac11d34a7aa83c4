! A Fortran host calling umat (libcasmf_umat.so) the way Abaqus does (docs/umat.md): the same
! algorithm as umat_host.c, increment by increment, Newton iterations on the stress-controlled
! components with DDSDDE, each iteration from the STRESS and STATEV of the start of the increment.
! Usage: umat_host_f PROPS_FILE PLAN_FILE PATH_CSV SUMMARY_JSON (formats in umat_host.c).
module host_data
  implicit none
  integer, parameter :: dp = kind(1.0d0), nstatv = 14, maxrows = 4000
  real(dp) :: props(34), rows(32, 0:maxrows - 1)
  integer :: nrows = 0, ntens, nstages, n_inc(16), mode(6, 16)
  real(dp) :: T0, T_end(16), val(6, 16), stress0(6)
  ! the point's state between increments
  real(dp) :: stress(6) = 0, statev(nstatv) = 0, stran(6) = 0, T, srsi = 0
  integer :: halvings = 0, calls = 0, cutbacks = 0, singular = 0
  real(dp) :: err(9) = 0
contains

  logical function read_inputs(pf, plan, csv)
    character(len=*), intent(in) :: pf, plan, csv
    character(len=4096) :: line
    integer :: i, k, ios
    read_inputs = .false.
    open (10, file=pf, status='old', action='read', iostat=ios)
    if (ios /= 0) return
    do i = 1, 34
      read (10, *, iostat=ios) props(i)   ! the first number of each line
      if (ios /= 0) return
    end do
    close (10)
    open (10, file=plan, status='old', action='read', iostat=ios)
    if (ios /= 0) return
    read (10, *, iostat=ios) ntens, T0, nstages
    if (ios /= 0 .or. nstages > 16) return
    read (10, *, iostat=ios) stress0(1:ntens)
    do k = 1, nstages
      read (10, *, iostat=ios) n_inc(k), T_end(k), mode(1:ntens, k), val(1:ntens, k)
      if (ios /= 0) return
    end do
    close (10)
    open (10, file=csv, status='old', action='read', iostat=ios)
    if (ios /= 0) return
    read (10, '(a)') line   ! header
    do
      read (10, '(a)', iostat=ios) line
      if (ios /= 0 .or. nrows >= maxrows) exit
      call parse_row(line, rows(:, nrows))
      nrows = nrows + 1
    end do
    close (10)
    read_inputs = .true.
  end function

  ! The first 32 comma-separated fields; an empty field (u_exc) becomes NaN.
  subroutine parse_row(line, v)
    use, intrinsic :: ieee_arithmetic, only: ieee_value, ieee_quiet_nan
    character(len=*), intent(in) :: line
    real(dp), intent(out) :: v(32)
    integer :: c, a, b, ios
    a = 1
    do c = 1, 32
      b = index(line(a:), ',')
      if (b == 0) then
        b = len_trim(line) + 1
      else
        b = a + b - 1
      end if
      if (b == a) then
        v(c) = ieee_value(v(c), ieee_quiet_nan)
      else
        read (line(a:b - 1), *, iostat=ios) v(c)
        if (ios /= 0) v(c) = ieee_value(v(c), ieee_quiet_nan)
      end if
      a = b + 1
    end do
  end subroutine

  ! Gaussian elimination with partial pivoting; .false. if a pivot is below 1e-12 of max |A|.
  logical function gauss(n, A, b)
    integer, intent(in) :: n
    real(dp), intent(inout) :: A(n, n), b(n)
    integer :: i, k, p
    real(dp) :: amax, f, row(n), t
    gauss = .false.
    amax = maxval(abs(A))
    do k = 1, n
      p = k - 1 + maxloc(abs(A(k:n, k)), 1)
      if (.not. abs(A(p, k)) > 1e-12_dp*amax) return
      row = A(k, :); A(k, :) = A(p, :); A(p, :) = row
      t = b(k); b(k) = b(p); b(p) = t
      do i = k + 1, n
        f = A(i, k)/A(k, k)
        A(i, k:n) = A(i, k:n) - f*A(k, k:n)
        b(i) = b(i) - f*b(k)
      end do
    end do
    do k = n, 1, -1
      b(k) = (b(k) - dot_product(A(k, k + 1:n), b(k + 1:n)))/A(k, k)
    end do
    gauss = .true.
  end function

  ! A x = b, or where A is singular the near minimum-norm solution (A^T A + mu I) x = A^T b.
  logical function solve(n, A, b)
    integer, intent(in) :: n
    real(dp), intent(inout) :: A(n, n), b(n)
    real(dp) :: A0(n, n), b0(n), N2(n, n), dmax
    integer :: i
    A0 = A; b0 = b
    solve = gauss(n, A, b)
    if (solve) return
    singular = singular + 1
    N2 = matmul(transpose(A0), A0)
    b = matmul(transpose(A0), b0)
    dmax = 0
    do i = 1, n
      dmax = max(dmax, N2(i, i))
    end do
    do i = 1, n
      N2(i, i) = N2(i, i) + 1e-10_dp*dmax
    end do
    solve = gauss(n, N2, b)
  end function
end module host_data

module host_run
  use host_data
  implicit none
contains

  ! One call of umat with the arguments Abaqus passes (unused ones as dummies).
  subroutine call_umat(s, sv, D, dT, dstran, temp, dtemp, pnewdt)
    real(dp), intent(inout) :: s(6), sv(nstatv)
    real(dp), intent(out) :: D(ntens, ntens), dT(6), pnewdt
    real(dp), intent(in) :: dstran(6), temp, dtemp
    real(dp) :: sse, spd, scd, rpl, drplde(6), drpldt, time(2), dtime, predef(1), dpred(1)
    real(dp) :: coords(3), drot(3, 3), celent, dfgrd0(3, 3), dfgrd1(3, 3)
    integer :: jstep(4), ndi, nshr, noel, npt, layer, kspt, kinc, nprops, nst
    character(len=80) :: cmname
    external umat
    sse = 0; spd = 0; scd = 0; rpl = 0; drplde = 0; drpldt = 0; time = 0; dtime = 1
    predef = 0; dpred = 0; coords = 0; celent = 1
    drot = reshape([1, 0, 0, 0, 1, 0, 0, 0, 1], [3, 3]); dfgrd0 = drot; dfgrd1 = drot
    jstep = [1, 1, 0, 0]; ndi = 3; nshr = ntens - 3; noel = 1; npt = 1; layer = 1; kspt = 1
    kinc = 1; nprops = 34; nst = nstatv; cmname = 'CASMF'
    pnewdt = 1e30_dp
    call umat(s, sv, D, sse, spd, scd, rpl, dT, drplde, drpldt, stran, dstran, time, dtime, &
              temp, dtemp, predef, dpred, cmname, ndi, nshr, ntens, nst, props, nprops, coords, &
              drot, pnewdt, celent, dfgrd0, dfgrd1, noel, npt, layer, kspt, jstep, kinc)
    calls = calls + 1
  end subroutine

  ! One (sub-)increment of stage k to the stage fraction tt; on success the state advances.
  logical function attempt(k, tt, start_net, start_eps, T_start, guess)
    integer, intent(in) :: k
    real(dp), intent(in) :: tt, start_net(6), start_eps(6), T_start
    real(dp), intent(inout) :: guess(6)
    real(dp) :: T_tt, dstran(6), target(6), scale, s(6), sv(nstatv), D(ntens, ntens), dT(6)
    real(dp) :: pnewdt, srsi_new, res(6), Kss(6, 6), big, cut
    integer :: S_(6), ns, a, i, j, it
    attempt = .false.
    T_tt = T_start + tt*(T_end(k) - T_start)
    dstran = 0; target = 0; ns = 0
    do a = 1, ntens
      if (mode(a, k) == 1) then
        dstran(a) = (start_eps(a) + tt*val(a, k)) - stran(a)
      else
        ns = ns + 1; S_(ns) = a
        dstran(a) = guess(a)
        target(a) = start_net(a)
        if (mode(a, k) == 2) target(a) = start_net(a) + tt*(val(a, k) - start_net(a))
      end if
    end do
    scale = props(17)   ! p_min, as the driver
    do i = 1, ns
      scale = max(scale, abs(target(S_(i))))
    end do
    do it = 0, 30
      s = stress; sv = statev
      call call_umat(s, sv, D, dT, dstran, T, T_tt - T, pnewdt)
      if (pnewdt < 1) cutbacks = cutbacks + 1
      if (nint(sv(11)) == 4) return   ! the UMAT failed: Abaqus would cut back
      srsi_new = sv(9)*sv(8)
      big = 0
      do i = 1, ns
        a = S_(i)
        res(i) = s(a) - target(a)
        if (a <= 3) res(i) = res(i) + srsi_new
        big = max(big, abs(res(i)))
      end do
      if (big <= 1e-13_dp*scale) then
        stress = s; statev = sv
        stran(1:ntens) = stran(1:ntens) + dstran(1:ntens)
        guess = dstran
        T = T_tt; srsi = srsi_new
        attempt = .true.
        return
      end if
      do i = 1, ns
        do j = 1, ns
          Kss(i, j) = D(S_(i), S_(j))
        end do
      end do
      if (.not. solve(ns, Kss(1:ns, 1:ns), res(1:ns))) return
      big = maxval(abs(res(1:ns)))
      cut = 1
      if (big > 0.02_dp) cut = 0.02_dp/big   ! a runaway correction is cut, as the driver
      do i = 1, ns
        dstran(S_(i)) = dstran(S_(i)) - cut*res(i)
      end do
    end do
  end function

  ! Largest differences to the row of step `step` (relative, as umat_host.c).
  subroutine compare(step)
    integer, intent(in) :: step
    integer, parameter :: col(6) = [21, 22, 23, 24, 26, 25]   ! 1-based path.csv columns
    real(dp) :: smax, emax, eps, pairs(3, 7), floor_
    integer :: a, c, i
    smax = 0; emax = 0
    do c = 0, 5
      smax = max(smax, abs(rows(21 + c, step)))
      emax = max(emax, abs(rows(27 + c, step)))
    end do
    do a = 1, ntens
      err(1) = max(err(1), abs(stress(a) - rows(col(a), step))/smax)
      eps = stran(a)
      if (a > 3) eps = 0.5_dp*stran(a)
      err(2) = max(err(2), abs(eps - rows(col(a) + 6, step))/emax)
    end do
    pairs(:, 1) = [3._dp, statev(1), rows(16, step)]
    pairs(:, 2) = [4._dp, statev(2), rows(18, step)]
    pairs(:, 3) = [5._dp, statev(3), rows(19, step)]
    pairs(:, 4) = [6._dp, statev(4), rows(6, step)]
    pairs(:, 5) = [7._dp, statev(6), rows(15, step)]
    pairs(:, 6) = [8._dp, statev(8), rows(4, step)]
    pairs(:, 7) = [9._dp, statev(9), rows(5, step)]
    do i = 1, 7
      floor_ = tiny(1._dp)
      if (i == 5) floor_ = 1e-3_dp
      if (i == 6) floor_ = 1e3_dp
      c = nint(pairs(1, i))
      err(c) = max(err(c), abs(pairs(2, i) - pairs(3, i))/max(abs(pairs(3, i)), floor_))
    end do
  end subroutine
  ! The final state against the "final" object of summary.json (17 digits), relative differences.
  real(dp) function compare_final(file)
    character(len=*), intent(in) :: file
    character(len=6), parameter :: keys(8) = ['p_star', 'q     ', 'p0    ', 's0    ', 'R     ', &
                                              'e     ', 'ev    ', 'ea    ']
    character(len=512) :: line
    real(dp) :: mine(8), ref(8), sg(6), p, q, d
    integer :: ios, i, c, e
    logical :: inside
    sg = 0
    sg(1:ntens) = stress(1:ntens)
    p = -(sg(1) + sg(2) + sg(3))/3
    q = sqrt(0.5_dp*((sg(1) - sg(2))**2 + (sg(2) - sg(3))**2 + (sg(3) - sg(1))**2) + &
             3*(sg(4)**2 + sg(5)**2 + sg(6)**2))
    mine = [p, q, statev(1), statev(2), statev(3), statev(4), -(stran(1) + stran(2) + stran(3)), &
            -stran(3)]
    ref = -huge(1._dp)
    compare_final = huge(1._dp)
    open (11, file=file, status='old', action='read', iostat=ios)
    if (ios /= 0) return
    inside = .false.
    do
      read (11, '(a)', iostat=ios) line
      if (ios /= 0) exit
      if (index(line, '"final"') > 0) inside = .true.
      if (.not. inside) cycle
      if (index(line, '}') > 0) exit
      do i = 1, 8
        c = index(line, '"'//trim(keys(i))//'":')
        if (c == 0) cycle
        c = c + len_trim(keys(i)) + 3
        e = index(line(c:), ',')
        if (e == 0) then
          e = len_trim(line)
        else
          e = c + e - 2
        end if
        read (line(c:e), *, iostat=ios) ref(i)
      end do
    end do
    close (11)
    compare_final = 0
    do i = 1, 8
      d = abs(mine(i) - ref(i))/max(abs(ref(i)), merge(1e-3_dp, tiny(1._dp), i >= 7))
      write (*, '(a,a,es25.17,a,es25.17,a,es9.2)') '  final ', keys(i), mine(i), '  driver', &
        ref(i), '  relative difference', d
      if (.not. d <= compare_final) compare_final = d
    end do
  end function
end module host_run

program umat_host_f
  use host_run
  implicit none
  character(len=1024) :: pf, plan, csv, summary
  character(len=6), parameter :: names(9) = ['stress', 'strain', 'p0    ', 's0    ', 'R     ', &
                                             'e     ', 'eq_p  ', 'si    ', 'Sr    ']
  real(dp) :: start_net(6), start_eps(6), guess(6), T_start, tf, t_b, dt, dt_min, left, m, tt
  integer :: k, inc, step, i, a
  logical :: bad
  if (command_argument_count() /= 4) then
    write (0, '(a)') 'usage: umat_host_f PROPS_FILE PLAN_FILE PATH_CSV SUMMARY_JSON'
    stop 2
  end if
  call get_command_argument(1, pf)
  call get_command_argument(2, plan)
  call get_command_argument(3, csv)
  call get_command_argument(4, summary)
  if (.not. read_inputs(trim(pf), trim(plan), trim(csv))) then
    write (0, '(a)') 'umat_host_f: cannot read the inputs'
    stop 3
  end if
  stress(1:ntens) = stress0(1:ntens)
  T = T0
  step = 0
  do k = 1, nstages
    start_net = stress
    do a = 1, 3
      start_net(a) = stress(a) + srsi
    end do
    start_eps = stran; guess = 0; T_start = T; tf = 0
    do inc = 0, n_inc(k) - 1
      t_b = real(inc + 1, dp)/n_inc(k)
      dt = t_b - tf
      dt_min = dt*2._dp**(-12)
      do while (tf < t_b)   ! equal sub-increments over what is left, as the driver
        left = t_b - tf
        m = ceiling(left/dt*(1 - 1e-12_dp))
        tt = tf + left/m
        if (m <= 1) tt = t_b
        if (attempt(k, tt, start_net, start_eps, T_start, guess)) then
          tf = tt
        else
          dt = 0.5_dp*(tt - tf)
          halvings = halvings + 1
          if (dt < dt_min) then
            write (0, '(a,i0,a,i0,a)') 'umat_host_f: stage ', k, ' increment ', inc + 1, &
              ' cannot be integrated'
            stop 1
          end if
        end if
      end do
      step = step + 1
      if (step >= nrows) then
        write (0, '(a,i0)') 'umat_host_f: path.csv has no row for step ', step
        stop 1
      end if
      if (nint(rows(2, step)) /= step) then
        write (0, '(a,i0)') 'umat_host_f: path.csv row mismatch at step ', step
        stop 1
      end if
      call compare(step)
    end do
  end do
  bad = step /= nrows - 1
  write (*, '(a,i0,a,i0,a,i0,a,i0,a,i0,a)') 'umat_host_f: ', step, ' increments (', halvings, &
    ' halvings), ', calls, ' umat calls (', cutbacks, ' with PNEWDT < 1), ', singular, &
    ' singular DDSDDE blocks'
  do i = 1, 9
    write (*, '(a,a,es10.3)') '  max relative difference ', names(i), err(i)
    if (.not. err(i) <= 1e-10_dp) bad = .true.   ! a NaN fails
  end do
  if (.not. compare_final(trim(summary)) <= 1e-10_dp) bad = .true.
  if (bad) then
    write (0, '(a)') 'umat_host_f: differences above 1e-10'
    stop 1
  end if
end program
