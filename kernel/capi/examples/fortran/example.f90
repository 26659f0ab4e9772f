! The gdisph C interface from Fortran 2008 (iso_c_binding): Toro's test 1 with the exact
! Riemann solver, and one GDISPH pair force in 3D checked for momentum antisymmetry and
! against the same formula evaluated here (the Wendland C2 kernel, the DISPH density sums
! and the pair force written out in Fortran; only p* comes from the library). The inputs and
! the expected values are read from kernel/capi/examples/expected.txt, their one place (with
! their sources). Stops with a non-zero exit code on any failure.
!
! Build and run (kernel/capi/examples/run.sh does this):
!   cargo build --release -p gdisph-capi
!   gfortran -std=f2008 -O2 kernel/capi/examples/fortran/example.f90 \
!       target/release/libgdisph_capi.a -lm -lpthread -ldl -o example_fortran
!   ./example_fortran kernel/capi/examples/expected.txt

! The structs and functions of gdisph.h that this program uses, declared with bind(c).
module gdisph
  use, intrinsic :: iso_c_binding
  implicit none

  integer(c_int), parameter :: GDISPH_OK = 0, GDISPH_ERR_NULL_POINTER = 1, GDISPH_ERR_INVALID_GAMMA = 3, &
       GDISPH_ERR_INVALID_PARTICLE = 9
  integer(c_int), parameter :: GDISPH_KERNEL_WENDLAND_C2 = 1, GDISPH_SOLVER_EXACT = 0
  integer(c_int), parameter :: GDISPH_WAVE_SHOCK = 0, GDISPH_WAVE_RAREFACTION = 1

  type, bind(c) :: gdisph_primitive_f64
     real(c_double) :: rho, u, p
  end type gdisph_primitive_f64

  type, bind(c) :: gdisph_star_state_f64
     real(c_double) :: p, u, rho_left, rho_right, left_head, left_tail, right_head, right_tail
     integer(c_int) :: left_wave, right_wave
     integer(c_int32_t) :: iterations
  end type gdisph_star_state_f64

  type, bind(c) :: gdisph_particle_f64
     real(c_double) :: position(3), velocity(3), mass, u, h
  end type gdisph_particle_f64

  type, bind(c) :: gdisph_density_sum_f64
     real(c_double) :: rho = 0, drho_dh = 0, y = 0, dy_dh = 0, div = 0, curl(3) = 0
     integer(c_int32_t) :: neighbours = 0
  end type gdisph_density_sum_f64

  type, bind(c) :: gdisph_derived_f64
     real(c_double) :: rho, y, x, pressure, sound_speed, f_grad, div_v, curl_v, balsara
     real(c_double) :: mass_density, grad_h_correction
  end type gdisph_derived_f64

  type, bind(c) :: gdisph_force_f64
     real(c_double) :: dv_dt(3), du_dt, v_sig
  end type gdisph_force_f64

  type, bind(c) :: gdisph_gdisph_params_f64
     real(c_double) :: gamma
     integer(c_int) :: kernel, solver, pressure_switch
     real(c_double) :: switch_beta
  end type gdisph_gdisph_params_f64

  interface
     integer(c_int) function gdisph_riemann_exact_f64(gamma, left, right, star) bind(c)
       import :: c_int, c_double, gdisph_primitive_f64, gdisph_star_state_f64
       real(c_double), value :: gamma
       type(gdisph_primitive_f64), intent(in) :: left, right
       type(gdisph_star_state_f64), intent(out) :: star
     end function gdisph_riemann_exact_f64

     integer(c_int) function gdisph_riemann_exact_sample_f64(gamma, left, right, xi, n, out) bind(c)
       import :: c_int, c_double, c_size_t, gdisph_primitive_f64
       real(c_double), value :: gamma
       type(gdisph_primitive_f64), intent(in) :: left, right
       real(c_double), intent(in) :: xi(*)
       integer(c_size_t), value :: n
       type(gdisph_primitive_f64), intent(out) :: out(*)
     end function gdisph_riemann_exact_sample_f64

     integer(c_int) function gdisph_gdisph_params_default_f64(params) bind(c)
       import :: c_int, gdisph_gdisph_params_f64
       type(gdisph_gdisph_params_f64), intent(out) :: params
     end function gdisph_gdisph_params_default_f64

     integer(c_int) function gdisph_gdisph_new_f64(params, scheme) bind(c)
       import :: c_int, c_ptr, gdisph_gdisph_params_f64
       type(gdisph_gdisph_params_f64), intent(in) :: params
       type(c_ptr), intent(out) :: scheme
     end function gdisph_gdisph_new_f64

     integer(c_int) function gdisph_gdisph_free_f64(scheme) bind(c)
       import :: c_int, c_ptr
       type(c_ptr), value :: scheme
     end function gdisph_gdisph_free_f64

     integer(c_int) function gdisph_gdisph_density_self_3d_f64(scheme, i, sum) bind(c)
       import :: c_int, c_ptr, gdisph_particle_f64, gdisph_density_sum_f64
       type(c_ptr), value :: scheme
       type(gdisph_particle_f64), intent(in) :: i
       type(gdisph_density_sum_f64), intent(inout) :: sum
     end function gdisph_gdisph_density_self_3d_f64

     integer(c_int) function gdisph_gdisph_density_neighbour_3d_f64(scheme, i, j, sum) bind(c)
       import :: c_int, c_ptr, gdisph_particle_f64, gdisph_density_sum_f64
       type(c_ptr), value :: scheme
       type(gdisph_particle_f64), intent(in) :: i, j
       type(gdisph_density_sum_f64), intent(inout) :: sum
     end function gdisph_gdisph_density_neighbour_3d_f64

     integer(c_int) function gdisph_gdisph_density_finish_3d_f64(scheme, i, sum, derived) bind(c)
       import :: c_int, c_ptr, gdisph_particle_f64, gdisph_density_sum_f64, gdisph_derived_f64
       type(c_ptr), value :: scheme
       type(gdisph_particle_f64), intent(in) :: i
       type(gdisph_density_sum_f64), intent(in) :: sum
       type(gdisph_derived_f64), intent(out) :: derived
     end function gdisph_gdisph_density_finish_3d_f64

     integer(c_int) function gdisph_gdisph_force_3d_f64(scheme, i, di, j, dj, force) bind(c)
       import :: c_int, c_ptr, gdisph_particle_f64, gdisph_derived_f64, gdisph_force_f64
       type(c_ptr), value :: scheme
       type(gdisph_particle_f64), intent(in) :: i, j
       type(gdisph_derived_f64), intent(in) :: di, dj
       type(gdisph_force_f64), intent(inout) :: force
     end function gdisph_gdisph_force_3d_f64
  end interface
end module gdisph

program example
  use, intrinsic :: iso_c_binding
  use gdisph
  implicit none
  integer :: failures = 0
  ! The path of expected.txt (the program's argument).
  character(len=4096) :: expected_path = 'expected.txt'

  if (command_argument_count() > 0) call get_command_argument(1, expected_path)
  call toro_test_1()
  call one_gdisph_pair()
  if (failures > 0) then
     write (*, '(i0, a)') failures, ' check(s) failed'
     error stop 1
  end if
  write (*, '(a)') 'Fortran example: all checks passed'

contains

  subroutine check(ok, what)
    logical, intent(in) :: ok
    character(*), intent(in) :: what
    if (.not. ok) then
       write (*, '(2a)') 'FAIL: ', what
       failures = failures + 1
    end if
  end subroutine check

  subroutine ok(rc, what)
    integer(c_int), intent(in) :: rc
    character(*), intent(in) :: what
    if (rc /= GDISPH_OK) then
       write (*, '(3a, i0)') 'FAIL: ', what, ' returned ', rc
       error stop 1
    end if
  end subroutine ok

  ! The numbers after `name` on its line of expected.txt; stops the program if there is no such
  ! line or it has fewer numbers than `values`.
  subroutine expected(name, values)
    character(*), intent(in) :: name
    real(c_double), intent(out) :: values(:)
    character(len=1024) :: line
    character(len=64) :: key
    integer :: unit, ios
    open (newunit=unit, file=trim(expected_path), status='old', action='read', iostat=ios)
    if (ios /= 0) then
       write (*, '(3a)') 'FAIL: cannot open ', trim(expected_path), &
            ' (pass the path of kernel/capi/examples/expected.txt)'
       error stop 1
    end if
    do
       read (unit, '(a)', iostat=ios) line
       if (ios /= 0) exit
       if (line(1:1) == '#' .or. len_trim(line) == 0) cycle
       read (line, *) key
       if (key /= name) cycle
       read (line, *, iostat=ios) key, values
       close (unit)
       if (ios /= 0) then
          write (*, '(4a, i0, a)') 'FAIL: ', trim(expected_path), ': ', name, ' has fewer than ', size(values), ' numbers'
          error stop 1
       end if
       return
    end do
    close (unit)
    write (*, '(4a)') 'FAIL: ', trim(expected_path), ' has no line ', name
    error stop 1
  end subroutine expected

  ! A Riemann state from expected.txt.
  type(gdisph_primitive_f64) function expected_state(name)
    character(*), intent(in) :: name
    real(c_double) :: v(3)
    call expected(name, v)
    expected_state = gdisph_primitive_f64(v(1), v(2), v(3))
  end function expected_state

  ! A particle from expected.txt.
  type(gdisph_particle_f64) function expected_particle(name)
    character(*), intent(in) :: name
    real(c_double) :: v(9)
    call expected(name, v)
    expected_particle = gdisph_particle_f64(v(1:3), v(4:6), v(7), v(8), v(9))
  end function expected_particle

  ! Checks `value` against the expected `name` (a value and an absolute tolerance).
  subroutine check_tabulated(name, value)
    character(*), intent(in) :: name
    real(c_double), intent(in) :: value
    real(c_double) :: e(2)
    call expected(name, e)
    call check(abs(value - e(1)) <= e(2), name)
  end subroutine check_tabulated

  ! Checks a pair force against the expected `name` (dv/dt, du/dt, relative tolerance).
  subroutine check_force(name, f)
    character(*), intent(in) :: name
    type(gdisph_force_f64), intent(in) :: f
    real(c_double) :: e(5)
    call expected(name, e)
    call check(all(abs(f%dv_dt - e(1:3)) <= e(5) * maxval(abs(e(1:3)))), name // ' dv_dt')
    call check(abs(f%du_dt - e(4)) <= e(5) * abs(e(4)), name // ' du_dt')
  end subroutine check_force

  logical function close_to(a, b, rel)
    real(c_double), intent(in) :: a, b, rel
    close_to = abs(a - b) <= rel * max(abs(a), abs(b))
  end function close_to

  ! Wendland C2 in 3D, H = 2h: W = 21/(2 pi H^3) (1-q)^4 (1+4q), dW/dr = 21/(2 pi H^4) (-20 q (1-q)^3).
  subroutine wendland_c2_3d(r, h, w, dw_dr, dw_dh)
    real(c_double), intent(in) :: r, h
    real(c_double), intent(out) :: w, dw_dr, dw_dh
    real(c_double), parameter :: pi = 3.14159265358979323846_c_double
    real(c_double) :: big_h, q, norm, a
    big_h = 2 * h
    q = r / big_h
    if (q >= 1) then
       w = 0
       dw_dr = 0
       dw_dh = 0
       return
    end if
    norm = 21 / (2 * pi) / big_h**3
    a = 1 - q
    w = norm * a**4 * (1 + 4 * q)
    dw_dr = norm / big_h * (-20 * q * a**3)
    dw_dh = -(3 * w + r * dw_dr) / h
  end subroutine wendland_c2_3d

  subroutine toro_test_1()
    type(gdisph_primitive_f64) :: left, right, w(4)
    type(gdisph_star_state_f64) :: star
    real(c_double) :: xi(4) = [-2.0_c_double, 0.5_c_double, 1.5_c_double, 2.0_c_double], gamma(1)
    call expected('toro1_gamma', gamma)
    left = expected_state('toro1_left')
    right = expected_state('toro1_right')
    call ok(gdisph_riemann_exact_f64(gamma(1), left, right, star), 'gdisph_riemann_exact_f64')
    write (*, '(a, f9.6, a, f9.6, a, i0, a)') 'Toro test 1 (exact): p* = ', star%p, ', u* = ', star%u, ', ', &
         star%iterations, ' iterations'
    ! Toro (2009), Table 4.3.
    call check_tabulated('toro1_p_star', star%p)
    call check_tabulated('toro1_u_star', star%u)
    call check_tabulated('toro1_rho_star_left', star%rho_left)
    call check_tabulated('toro1_rho_star_right', star%rho_right)
    call check(star%left_wave == GDISPH_WAVE_RAREFACTION .and. star%right_wave == GDISPH_WAVE_SHOCK, 'waves')
    call ok(gdisph_riemann_exact_sample_f64(gamma(1), left, right, xi, 4_c_size_t, w), 'sample')
    call check(w(1)%rho == left%rho .and. w(2)%rho == star%rho_left .and. w(3)%rho == star%rho_right .and. &
         w(4)%p == right%p, 'sampled states')
    call check(gdisph_riemann_exact_f64(1.0_c_double, left, right, star) == GDISPH_ERR_INVALID_GAMMA, 'gamma = 1')
  end subroutine toro_test_1

  subroutine one_gdisph_pair()
    real(c_double) :: gamma, v(1)
    type(gdisph_gdisph_params_f64) :: params
    type(c_ptr) :: scheme
    type(gdisph_particle_f64) :: pi, pj, bad
    type(gdisph_density_sum_f64) :: si, sj
    type(gdisph_derived_f64) :: di, dj
    type(gdisph_force_f64) :: fi, fj, untouched
    type(gdisph_primitive_f64) :: left, right
    type(gdisph_star_state_f64) :: star
    real(c_double) :: qi, qj, fgi, fgj, rho_i, rho_j, p_i, p_j, rij(3), vij(3), e(3), r
    real(c_double) :: w, dwi, dwj, dh, ai, aj, expected_dv(3), expected_du, scale, energy
    integer :: k

    call expected('pair_gamma', v)
    gamma = v(1)
    call ok(gdisph_gdisph_params_default_f64(params), 'params_default')
    params%gamma = gamma
    params%kernel = GDISPH_KERNEL_WENDLAND_C2
    params%solver = GDISPH_SOLVER_EXACT
    call ok(gdisph_gdisph_new_f64(params, scheme), 'gdisph_gdisph_new_f64')

    pi = expected_particle('pair_i')
    pj = expected_particle('pair_j')

    call ok(gdisph_gdisph_density_self_3d_f64(scheme, pi, si), 'density_self i')
    call ok(gdisph_gdisph_density_neighbour_3d_f64(scheme, pi, pj, si), 'density_neighbour i')
    call ok(gdisph_gdisph_density_self_3d_f64(scheme, pj, sj), 'density_self j')
    call ok(gdisph_gdisph_density_neighbour_3d_f64(scheme, pj, pi, sj), 'density_neighbour j')
    call ok(gdisph_gdisph_density_finish_3d_f64(scheme, pi, si, di), 'density_finish i')
    call ok(gdisph_gdisph_density_finish_3d_f64(scheme, pj, sj, dj), 'density_finish j')
    call ok(gdisph_gdisph_force_3d_f64(scheme, pi, di, pj, dj, fi), 'force i')
    call ok(gdisph_gdisph_force_3d_f64(scheme, pj, dj, pi, di, fj), 'force j')
    write (*, '(a, 3es18.10, a, es18.10)') 'GDISPH pair: dv_i/dt =', fi%dv_dt, ', du_i/dt =', fi%du_dt

    ! The values of gdisph-kernel's Rust code.
    call check_force('pair_force_i', fi)
    call check_force('pair_force_j', fj)

    ! Momentum antisymmetry, pair energy conservation, heating in a compression.
    scale = maxval(abs(pi%mass * fi%dv_dt))
    call check(all(abs(pi%mass * fi%dv_dt + pj%mass * fj%dv_dt) <= 1e-14_c_double * scale), 'momentum antisymmetry')
    energy = pi%mass * fi%du_dt + pj%mass * fj%du_dt + pi%mass * dot_product(pi%velocity, fi%dv_dt) &
         + pj%mass * dot_product(pj%velocity, fj%dv_dt)
    call check(abs(energy) <= 1e-13_c_double * scale, 'pair energy conservation')
    call check(fi%du_dt > 0 .and. fj%du_dt > 0, 'approaching particles heat up')

    ! The same numbers from the formulas, computed here.
    call disph_side(pi, pj, qi, fgi)
    call disph_side(pj, pi, qj, fgj)
    rho_i = qi / pi%u
    rho_j = qj / pj%u
    p_i = (gamma - 1) * qi
    p_j = (gamma - 1) * qj
    call check(close_to(di%y, qi, 1e-13_c_double) .and. close_to(dj%y, qj, 1e-13_c_double), 'q_i, q_j')
    call check(close_to(di%f_grad, fgi, 1e-13_c_double) .and. close_to(dj%f_grad, fgj, 1e-13_c_double), 'f_i, f_j')
    rij = pi%position - pj%position
    vij = pi%velocity - pj%velocity
    r = norm2(rij)
    e = -rij / r
    left = gdisph_primitive_f64(rho_i, dot_product(pi%velocity, e), p_i)
    right = gdisph_primitive_f64(rho_j, dot_product(pj%velocity, e), p_j)
    call ok(gdisph_riemann_exact_f64(gamma, left, right, star), 'pair Riemann problem')
    call check(star%p > max(p_i, p_j), 'a compression: p* above both pressures')
    call wendland_c2_3d(r, pi%h, w, dwi, dh)
    call wendland_c2_3d(r, pj%h, w, dwj, dh)
    ai = fgi * star%p / qi**2 * (pi%mass * pi%u) * (pj%mass * pj%u) / pi%mass
    aj = fgj * star%p / qj**2 * (pi%mass * pi%u) * (pj%mass * pj%u) / pi%mass
    expected_dv = -(ai * rij / r * dwi + aj * rij / r * dwj)
    expected_du = ai * dot_product(vij, rij / r * dwi)
    do k = 1, 3
       call check(abs(fi%dv_dt(k) - expected_dv(k)) <= 1e-12_c_double * scale / pi%mass, 'dv_i/dt from the formula')
    end do
    call check(close_to(fi%du_dt, expected_du, 1e-12_c_double), 'du_i/dt from the formula')

    bad = pi
    bad%h = -1
    untouched = fi
    call check(gdisph_gdisph_force_3d_f64(scheme, bad, di, pj, dj, untouched) == GDISPH_ERR_INVALID_PARTICLE, 'h < 0')
    call check(untouched%du_dt == fi%du_dt, 'output untouched on error')
    call ok(gdisph_gdisph_free_f64(scheme), 'gdisph_gdisph_free_f64')
  end subroutine one_gdisph_pair

  ! q_a = U_a W(0, h_a) + U_b W(r, h_a) and the grad-h factor f_a of a two-particle system.
  subroutine disph_side(a, b, q, f)
    type(gdisph_particle_f64), intent(in) :: a, b
    real(c_double), intent(out) :: q, f
    real(c_double) :: w0, dw0, dh0, w, dw, dh, dq_dh
    call wendland_c2_3d(0.0_c_double, a%h, w0, dw0, dh0)
    call wendland_c2_3d(norm2(a%position - b%position), a%h, w, dw, dh)
    q = a%mass * a%u * w0 + b%mass * b%u * w
    dq_dh = a%mass * a%u * dh0 + b%mass * b%u * dh
    f = 1 / max(0.01_c_double, 1 + a%h / (3 * q) * dq_dh)
  end subroutine disph_side
end program example
