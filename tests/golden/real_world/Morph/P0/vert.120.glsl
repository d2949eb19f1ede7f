#version 120

uniform vec4 Globals[7];
attribute vec4 a_POSITION0;
attribute vec4 a_POSITION1;
attribute vec3 a_NORMAL0;
attribute vec4 a_TANGENT0;
varying vec3 v_NORMAL0;
varying vec4 v_TANGENT0;
varying vec3 v_BINORMAL0;
varying vec4 v_COLOR1;
vec3 Gains;

float lantern_determinant(mat2 m) { return m[0][0] * m[1][1] - m[1][0] * m[0][1]; }
float lantern_determinant(mat3 m)
{
    return dot(m[0], cross(m[1], m[2]));
}
float lantern_determinant(mat4 m)
{
    float b00 = m[0][0] * m[1][1] - m[0][1] * m[1][0];
    float b01 = m[0][0] * m[1][2] - m[0][2] * m[1][0];
    float b02 = m[0][0] * m[1][3] - m[0][3] * m[1][0];
    float b03 = m[0][1] * m[1][2] - m[0][2] * m[1][1];
    float b04 = m[0][1] * m[1][3] - m[0][3] * m[1][1];
    float b05 = m[0][2] * m[1][3] - m[0][3] * m[1][2];
    float b06 = m[2][0] * m[3][1] - m[2][1] * m[3][0];
    float b07 = m[2][0] * m[3][2] - m[2][2] * m[3][0];
    float b08 = m[2][0] * m[3][3] - m[2][3] * m[3][0];
    float b09 = m[2][1] * m[3][2] - m[2][2] * m[3][1];
    float b10 = m[2][1] * m[3][3] - m[2][3] * m[3][1];
    float b11 = m[2][2] * m[3][3] - m[2][3] * m[3][2];
    return b00 * b11 - b01 * b10 + b02 * b09 + b03 * b08 - b04 * b07 + b05 * b06;
}

void main()
{
    Gains = Globals[4].xyz;
    vec4 _250 = mix(a_POSITION0, a_POSITION1, vec4(Globals[5].x)) * mat4(Globals[0], Globals[1], Globals[2], Globals[3]);
    mat4 _267 = transpose(mat4(Globals[0], Globals[1], Globals[2], Globals[3]));
    vec2 _222 = Globals[6].xy * (vec2(1.0, 0.9921875) * _250.w) + _250.xy;
    vec4 _338 = _250;
    _338.x = _222.x;
    _338.y = _222.y;
    gl_Position = _338;
    v_NORMAL0 = a_NORMAL0;
    v_TANGENT0 = a_TANGENT0;
    v_BINORMAL0 = cross(a_NORMAL0, a_TANGENT0.xyz);
    v_COLOR1 = vec4(Gains, lantern_determinant(mat3(_267[0].xyz, _267[1].xyz, _267[2].xyz)));
    gl_Position.z = 2.0 * gl_Position.z - gl_Position.w;
}

